$d0 << EOD
0.313276 0.0146174
0.340671 0.0303058
0.345102 0.0109842
0.350731 0.0308689
0.354219 0.00740403
0.422108 0.00537152
0.433391 0.00379559
0.510058 0.00273704
0.837734 0.0162382
0.881607 0.00709096
1.00007 0.0411133
1.08617 0.00335508
EOD
$d1 << EOD
1.43614 0.0474494
1.49458 0.0289443
1.57238 0.0191217
1.74243 0.0129867
2.0238 0.00912831
2.52686 0.00553173
3.42151 0.00299514
4.82151 0.00153036
EOD
$d2 << EOD
0.313276 0.062008064
0.340671 0.227412181
0.345102 0.0552766678
0.350731 0.194272232
0.354219 0.0291363862
0.422108 0.0221477764
0.433391 0.0146494368
0.510058 0.0102422654
0.837734 0.108977521
0.881607 0.0370361985
1.00007 0.333436651
1.08617 0.0145212947
EOD
$d3 << EOD
1.43614 0.14924376
1.49458 0.0939107555
1.57238 0.0625200768
1.74243 0.0426926223
2.0238 0.0299956664
2.52686 0.0183432821
3.42151 0.00995591784
4.82151 0.00511296392
EOD
set terminal svg size 960,420 dynamic font 'sans,12'
set output 'docs/results/plots/compare_spheres_256_lights_straight.svg'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 5.05905, graph 0 to 5.05905, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 5.05905, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 5.05905, graph 0 to 5.05905, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 5.05905, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set terminal pngcairo size 960,420 font 'sans,10'
set output 'docs/results/plots/compare_spheres_256_lights_straight.png'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 5.05905, graph 0 to 5.05905, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 5.05905, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 5.05905, graph 0 to 5.05905, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 5.05905, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
