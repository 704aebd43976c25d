add_subdirectory(light_paths)

lmm_test(integrators_tests SOURCES
  analytic_test.cpp
  render_invariants_test.cpp
  lmm_test.cpp
  refracted_test.cpp
  caustic_flux_test.cpp
  view_points_test.cpp
  shading_test.cpp
  stiff_cases_test.cpp
  instancing_test.cpp
  resource_limits_test.cpp
  light_sampling_test.cpp
  crop_and_trace_test.cpp
  hit_tape_test.cpp
  LIBS lmm_integrators
  SLOW RefractedShadows.IdenticalForAnyThreadCount
       RefractedShadows.SmoothGlassMeshCastsARefractedShadowInBothMethods
       RefractedShadows.LmmConvergesToRrtaAsTheStepShrinks
       RefractedShadows.ArrivalDirectionsBringLmmCloserToRrta
       RefractedShadows.AFacetedRefractorIsReportedThroughTheWarningSink
       RefractedShadows.QueriesCutAtTheSeedBudgetAreReportedOnce
       ViewLatticePoints.* Instancing.RendersAsTransformedCopies*
       LightMeshProperties.P1* LightMeshProperties.P2* LightMeshProperties.P3*
       Shading.PhongPowerInPlaceMatchesPow Shading.WeightedSumOverManyLightsEqualsTheSumOfOneLightTerms
       CausticFlux.* Scenes/StiffCases.* PsiWeights/* LightMeshKeys.*
       LightMeshProperties.ALightLyingOnASurface* LightMeshProperties.SmoothWeight*)
