# core: math, colour, scene description and loading, film/image output, errors, progress, options.
set(CORE_BASE_SOURCES
  error.cpp
  scene.cpp
  camera.cpp)

# Scene files, meshes and the located JSON they are read from.
set(CORE_SCENE_SOURCES
  json.cpp
  json_value.cpp
  json_reader.cpp
  scene_loader.cpp
  light_array.cpp
  transform.cpp
  shapes.cpp
  mesh_shapes.cpp
  obj_loader.cpp
  ply_loader.cpp
  ply_writer.cpp
  stl_loader.cpp
  gltf_loader.cpp
  gltf_materials.cpp
  model_stage.cpp)

# Images, their files, comparison, progress and statistics.
set(CORE_IMAGE_SOURCES
  image.cpp
  image_io.cpp
  image_compare.cpp
  image_merge.cpp
  progress.cpp
  stats.cpp
  view_checks.cpp)

add_library(lmm_core STATIC ${CORE_BASE_SOURCES} ${CORE_SCENE_SOURCES} ${CORE_IMAGE_SOURCES})
target_link_libraries(lmm_core
  PUBLIC lmm_flags
  PRIVATE OpenImageIO::OpenImageIO tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF
          fmt::fmt)
