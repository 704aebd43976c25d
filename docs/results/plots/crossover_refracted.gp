$map << EOD
0 0 2.02156
1 0 2.45164
2 0 2.72968
0 1 2.03921
1 1 2.52575
2 1 2.88106
0 2 1.97086
1 2 2.51983
2 2 2.88075
EOD
set xtics ('1' 0, '4' 1, '16' 2)
set ytics ('1100' 0, '10212' 1, '100500' 2)
set xlabel 'point lights'
set ylabel 'triangles'
set cblabel 'log2 speed-up (RRTA s / LMM s)'
set palette defined (-4 '#3b4cc0', 0 '#f7f7f7', 4 '#b40426')
set cbrange [-4:4]
set title 'LMM speed-up, refracted shadows (red: LMM faster)'
set xrange [-0.5:3-0.5]
set yrange [-0.5:3-0.5]
set terminal svg size 640,420 dynamic font 'sans,12'
set output 'docs/results/plots/crossover_refracted.svg'
plot $map using 1:2:(0.5):(0.5):3 with boxxyerror fc palette fs solid noborder notitle, $map using 1:2:(sprintf('%.2f', 2**$3)) with labels notitle
set terminal pngcairo size 640,420 font 'sans,10'
set output 'docs/results/plots/crossover_refracted.png'
plot $map using 1:2:(0.5):(0.5):3 with boxxyerror fc palette fs solid noborder notitle, $map using 1:2:(sprintf('%.2f', 2**$3)) with labels notitle
set output
