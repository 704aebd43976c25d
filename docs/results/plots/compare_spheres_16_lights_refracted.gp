$d0 << EOD
0.387499 0.0371508
0.485125 0.0152194
0.641432 0.0197415
0.642132 0.0381347
0.880626 0.0494421
0.942926 0.0203133
0.965292 0.0114353
1.27118 0.00890795
2.00124 0.0101668
3.15706 0.0074313
4.48423 0.00590107
7.57904 0.00652998
EOD
$d1 << EOD
1.13521 0.0673609
2.05948 0.0405611
3.8384 0.0260552
7.0833 0.0144016
EOD
$d2 << EOD
0.387499 0.277789309
0.485125 0.0890782802
0.641432 0.104345101
0.642132 0.246575546
0.880626 0.405913784
0.942926 0.139383643
0.965292 0.0567565855
1.27118 0.0452143782
2.00124 0.0570966724
3.15706 0.0369082647
4.48423 0.0293473508
7.57904 0.0337693648
EOD
$d3 << EOD
1.13521 0.279342263
2.05948 0.174676272
3.8384 0.112909698
7.0833 0.0626482242
EOD
set terminal svg size 960,420 dynamic font 'sans,12'
set output 'docs/results/plots/compare_spheres_16_lights_refracted.svg'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 17.3111, graph 0 to 17.3111, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 17.3111, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 17.3111, graph 0 to 17.3111, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 17.3111, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set terminal pngcairo size 960,420 font 'sans,10'
set output 'docs/results/plots/compare_spheres_16_lights_refracted.png'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 17.3111, graph 0 to 17.3111, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 17.3111, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 17.3111, graph 0 to 17.3111, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 17.3111, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
