$d0 << EOD
0.382265 0.0371508
0.480801 0.0152194
0.626338 0.0197415
0.639581 0.0381347
0.919212 0.0494421
0.957198 0.0114353
0.975974 0.0203133
1.25142 0.00890795
2.01427 0.0101668
3.08214 0.0074313
4.35332 0.00590107
7.32682 0.00652998
EOD
$d1 << EOD
1.12007 0.0673609
2.05526 0.0405611
3.7914 0.0260552
7.03263 0.0144016
EOD
$d2 << EOD
0.382265 0.277789309
0.480801 0.0890782802
0.626338 0.104345101
0.639581 0.246575546
0.919212 0.405913784
0.957198 0.0567565855
0.975974 0.139383643
1.25142 0.0452143782
2.01427 0.0570966724
3.08214 0.0369082647
4.35332 0.0293473508
7.32682 0.0337693648
EOD
$d3 << EOD
1.12007 0.279342263
2.05526 0.174676272
3.7914 0.112909698
7.03263 0.0626482242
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
set arrow from 17.2216, graph 0 to 17.2216, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 17.2216, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 17.2216, graph 0 to 17.2216, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 17.2216, graph 0.95 right offset -0.5,0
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
set arrow from 17.2216, graph 0 to 17.2216, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 17.2216, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 17.2216, graph 0 to 17.2216, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 17.2216, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
