$d0 << EOD
0.429517 0.0291397
0.436308 0.0548585
0.495985 0.0201449
0.507933 0.0268954
0.561788 0.0592939
0.63847 0.0181423
0.671456 0.0123991
0.985712 0.0113898
1.06784 0.0662279
1.08407 0.0300951
1.25818 0.0185749
2.07048 0.0127601
EOD
$d1 << EOD
0.251564 0.0976112
0.273891 0.0655501
0.323942 0.0411024
0.407866 0.0234256
EOD
$d2 << EOD
0.429517 0.116268224
0.436308 0.217954812
0.495985 0.0853456502
0.507933 0.123314638
0.561788 0.268389828
0.63847 0.0771039558
0.671456 0.0537678343
0.985712 0.0497641437
1.06784 0.298230783
1.08407 0.143645745
1.25818 0.0784851578
2.07048 0.0549250398
EOD
$d3 << EOD
0.251564 0.349200515
0.273891 0.232782517
0.323942 0.148172197
0.407866 0.0851977112
EOD
set terminal svg size 960,420 dynamic font 'sans,12'
set output 'docs/results/plots/compare_spheres_1000000_16_lights_straight.svg'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 0.49611, graph 0 to 0.49611, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.49611, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 0.49611, graph 0 to 0.49611, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.49611, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set terminal pngcairo size 960,420 font 'sans,10'
set output 'docs/results/plots/compare_spheres_1000000_16_lights_straight.png'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 0.49611, graph 0 to 0.49611, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.49611, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 0.49611, graph 0 to 0.49611, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.49611, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
