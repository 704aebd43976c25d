$map << EOD
0 0 -0.523887
1 0 0.0927625
2 0 1.18811
3 0 2.39714
4 0 3.36107
0 1 -0.69944
1 1 -0.0467135
2 1 1.1446
3 1 2.1372
4 1 3.11436
0 2 -1.51176
1 2 -1.01818
2 2 -0.180908
3 2 0.95579
4 2 1.75756
0 3 -1.39031
1 3 -1.26294
2 3 -1.08231
3 3 -0.832226
4 3 -0.505674
0 4 -0.738653
1 4 -1.01958
2 4 -0.910813
3 4 -0.957439
4 4 -1.39474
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
