$d0 << EOD
0.656046 0.0584407
0.724583 0.0539238
0.761523 0.0261488
0.816044 0.0242409
0.991613 0.0164185
1.31846 0.0655334
1.43751 0.0148746
1.64188 0.0280934
1.93496 0.00831179
2.90566 0.0158094
2.97269 0.00793505
6.10226 0.00910314
EOD
$d1 << EOD
0.619344 0.0982127
0.648924 0.0661531
0.729535 0.0417898
0.898245 0.0238684
1.00203 0.0123627
1.28452 0.00627094
1.70642 0.00313794
2.35708 0.00158442
EOD
$d2 << EOD
0.656046 0.255182288
0.724583 0.203157082
0.761523 0.0953019937
0.816044 0.106049045
0.991613 0.0680632794
1.31846 0.285531434
1.43751 0.0607236363
1.64188 0.127973825
1.93496 0.0378677963
2.90566 0.0618101933
2.97269 0.0352552124
6.10226 0.0379139816
EOD
$d3 << EOD
0.619344 0.347374438
0.648924 0.232073695
0.729535 0.148896608
0.898245 0.0854224209
1.00203 0.044462681
1.28452 0.0225573048
1.70642 0.0112604618
2.35708 0.00568849717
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
set arrow from 2.46265, graph 0 to 2.46265, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 2.46265, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 2.46265, graph 0 to 2.46265, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 2.46265, graph 0.95 right offset -0.5,0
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
set arrow from 2.46265, graph 0 to 2.46265, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 2.46265, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 2.46265, graph 0 to 2.46265, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 2.46265, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
