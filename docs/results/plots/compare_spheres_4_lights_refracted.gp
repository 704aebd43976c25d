$d0 << EOD
0.258832 0.043351
0.268245 0.0265686
0.272773 0.0213538
0.280991 0.0466523
0.365481 0.0184044
0.464685 0.0151172
0.614175 0.0264215
0.733708 0.0539502
0.806208 0.0169519
0.885994 0.0130655
1.24596 0.0107209
2.13477 0.0119854
EOD
$d1 << EOD
1.02538 0.0625753
1.86957 0.0336552
EOD
$d2 << EOD
0.258832 0.317488582
0.268245 0.154169387
0.272773 0.13224258
0.280991 0.304532264
0.365481 0.105168912
0.464685 0.0885496471
0.614175 0.18515534
0.733708 0.444441222
0.806208 0.104086502
0.885994 0.0741472184
1.24596 0.0607588677
2.13477 0.0682722491
EOD
$d3 << EOD
1.02538 0.236299598
1.86957 0.132045825
EOD
set terminal svg size 960,420 dynamic font 'sans,12'
set output 'docs/results/plots/compare_spheres_4_lights_refracted.svg'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 4.34995, graph 0 to 4.34995, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 4.34995, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 4.34995, graph 0 to 4.34995, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 4.34995, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set terminal pngcairo size 960,420 font 'sans,10'
set output 'docs/results/plots/compare_spheres_4_lights_refracted.png'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 4.34995, graph 0 to 4.34995, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 4.34995, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 4.34995, graph 0 to 4.34995, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 4.34995, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
