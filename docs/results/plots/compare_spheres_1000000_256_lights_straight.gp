$d0 << EOD
0.659499 0.0584407
0.721615 0.0539238
0.761139 0.0261488
0.806939 0.0242409
0.968841 0.0164185
1.33097 0.0655334
1.40297 0.0148746
1.63275 0.0280934
1.86693 0.00831179
2.80426 0.0158094
2.87083 0.00793505
5.779 0.00910314
EOD
$d1 << EOD
0.618999 0.0982127
0.652399 0.0661531
0.717263 0.0417898
0.881027 0.0238684
0.984313 0.0123627
1.26316 0.00627094
1.68137 0.00313794
2.25974 0.00158442
EOD
$d2 << EOD
0.659499 0.255182288
0.721615 0.203157082
0.761139 0.0953019937
0.806939 0.106049045
0.968841 0.0680632794
1.33097 0.285531434
1.40297 0.0607236363
1.63275 0.127973825
1.86693 0.0378677963
2.80426 0.0618101933
2.87083 0.0352552124
5.779 0.0379139816
EOD
$d3 << EOD
0.618999 0.347374438
0.652399 0.232073695
0.717263 0.148896608
0.881027 0.0854224209
0.984313 0.044462681
1.26316 0.0225573048
1.68137 0.0112604618
2.25974 0.00568849717
EOD
set terminal svg size 960,420 dynamic font 'sans,12'
set output 'docs/results/plots/compare_spheres_1000000_256_lights_straight.svg'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 2.43694, graph 0 to 2.43694, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 2.43694, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 2.43694, graph 0 to 2.43694, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 2.43694, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set terminal pngcairo size 960,420 font 'sans,10'
set output 'docs/results/plots/compare_spheres_1000000_256_lights_straight.png'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 2.43694, graph 0 to 2.43694, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 2.43694, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 2.43694, graph 0 to 2.43694, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 2.43694, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
