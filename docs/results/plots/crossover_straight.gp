$map << EOD
0 0 -0.410578
1 0 0.0922674
2 0 1.09671
3 0 2.14188
4 0 3.27028
0 1 -0.625411
1 1 -0.0667896
2 1 0.914542
3 1 1.93962
4 1 2.93496
0 2 -1.47669
1 2 -1.06524
2 2 -0.279646
3 2 0.676596
4 2 1.44597
0 3 -2.00318
1 3 -1.59405
2 3 -1.3736
3 3 -1.20593
4 3 -0.976898
0 4 -1.28445
1 4 -1.27575
2 4 -1.30561
3 4 -1.49048
4 4 -1.92601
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
