$map << EOD
0 0 2.14484
1 0 2.40622
2 0 2.75013
0 1 2.04154
1 1 2.51778
2 1 2.83112
0 2 1.95024
1 2 2.48284
2 2 2.80302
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
