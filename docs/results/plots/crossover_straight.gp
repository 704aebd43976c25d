$map << EOD
0 0 -0.469705
1 0 0.105187
2 0 1.22808
3 0 2.28921
4 0 3.37693
0 1 -0.706885
1 1 -0.0454278
2 1 1.15615
3 1 2.06852
4 1 3.12929
0 2 -1.52546
1 2 -1.04932
2 2 -0.19219
3 2 0.912276
4 2 1.73283
0 3 -1.43577
1 3 -1.36433
2 3 -1.10509
3 3 -0.894962
4 3 -0.532547
0 4 -0.831467
1 4 -0.86036
2 4 -0.921333
3 4 -1.03401
4 4 -1.42394
EOD
set xtics ('1' 0, '4' 1, '16' 2, '64' 3, '256' 4)
set ytics ('992' 0, '10082' 1, '99002' 2, '1013762' 3, '9900002' 4)
set xlabel 'point lights'
set ylabel 'triangles'
set cblabel 'log2 speed-up (RRTA s / LMM s)'
set palette defined (-4 '#3b4cc0', 0 '#f7f7f7', 4 '#b40426')
set cbrange [-4:4]
set title 'LMM speed-up, straight shadows (red: LMM faster)'
set xrange [-0.5:5-0.5]
set yrange [-0.5:5-0.5]
set terminal svg size 640,420 dynamic font 'sans,12'
set output 'docs/results/plots/crossover_straight.svg'
plot $map using 1:2:(0.5):(0.5):3 with boxxyerror fc palette fs solid noborder notitle, $map using 1:2:(sprintf('%.2f', 2**$3)) with labels notitle
set terminal pngcairo size 640,420 font 'sans,10'
set output 'docs/results/plots/crossover_straight.png'
plot $map using 1:2:(0.5):(0.5):3 with boxxyerror fc palette fs solid noborder notitle, $map using 1:2:(sprintf('%.2f', 2**$3)) with labels notitle
set output
