$map << EOD
0 0 -0.939653
1 0 -0.372751
2 0 0.665891
3 0 1.75578
4 0 2.90772
0 1 -1.0632
1 1 -0.412883
2 1 0.705121
3 1 1.53318
4 1 2.51582
0 2 -1.57441
1 2 -1.18357
2 2 -0.529909
3 2 0.369492
4 2 1.01196
0 3 -2.01244
1 3 -1.52825
2 3 -1.41065
3 3 -1.36752
4 3 -1.6219
0 4 -1.2315
1 4 -1.26671
2 4 -1.3116
3 4 -1.58848
4 4 -2.3903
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
