$map << EOD
0 0 -0.931205
1 0 -0.37627
2 0 0.75903
3 0 1.78948
4 0 2.94327
0 1 -1.05974
1 1 -0.429941
2 1 0.722509
3 1 1.61183
4 1 2.58919
0 2 -1.58755
1 2 -1.16176
2 2 -0.435719
3 2 0.525569
4 2 1.27858
0 3 -1.97752
1 3 -1.57888
2 3 -1.34829
3 3 -1.21537
4 3 -1.08374
0 4 -1.28874
1 4 -1.30671
2 4 -1.33862
3 4 -1.47361
4 4 -2.03072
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
