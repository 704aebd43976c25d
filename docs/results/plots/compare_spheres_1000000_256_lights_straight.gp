$d0 << EOD
0.868325 0.0584407
0.87842 0.0539238
1.08141 0.0261488
1.49284 0.0242409
1.75659 0.0655334
2.0099 0.0164185
3.02902 0.0148746
3.11848 0.0280934
4.46139 0.00831179
7.05453 0.0158094
7.7522 0.00793505
18.9486 0.00910314
EOD
$d1 << EOD
0.631427 0.0982127
0.668296 0.0661531
0.770449 0.0417898
0.842736 0.0238684
1.04108 0.0123627
1.26321 0.00627094
1.73582 0.00313794
2.30029 0.00158442
EOD
$d2 << EOD
0.868325 0.255182288
0.87842 0.203157082
1.08141 0.0953019937
1.49284 0.106049045
1.75659 0.285531434
2.0099 0.0680632794
3.02902 0.0607236363
3.11848 0.127973825
4.46139 0.0378677963
7.05453 0.0618101933
7.7522 0.0352552124
18.9486 0.0379139816
EOD
$d3 << EOD
0.631427 0.347374438
0.668296 0.232073695
0.770449 0.148896608
0.842736 0.0854224209
1.04108 0.044462681
1.26321 0.0225573048
1.73582 0.0112604618
2.30029 0.00568849717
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
set arrow from 2.42616, graph 0 to 2.42616, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 2.42616, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 2.42616, graph 0 to 2.42616, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 2.42616, graph 0.95 right offset -0.5,0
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
set arrow from 2.42616, graph 0 to 2.42616, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 2.42616, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 2.42616, graph 0 to 2.42616, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 2.42616, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
