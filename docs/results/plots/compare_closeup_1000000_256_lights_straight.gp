$d0 << EOD
0.743937 0.0110157
0.787028 0.0200479
0.908992 0.00573976
0.936827 0.00974641
0.960127 0.0174
1.13395 0.004969
1.47286 0.0289552
1.52279 0.0202238
2.0846 0.0106903
2.29434 0.00686114
2.40117 0.0190025
2.70889 0.0646294
EOD
$d1 << EOD
1.49982 0.0389208
1.58296 0.0266256
1.78765 0.0173675
2.10649 0.0107153
2.55187 0.00618981
3.11116 0.0033012
4.21044 0.0016971
5.68821 0.000858125
EOD
$d2 << EOD
0.743937 0.0553113008
0.787028 0.0952056721
0.908992 0.0336205294
0.936827 0.0482043566
0.960127 0.0875817903
1.13395 0.0290801479
1.47286 0.21694815
1.52279 0.116935025
2.0846 0.054932322
2.29434 0.034614159
2.40117 0.126025791
2.70889 0.516007752
EOD
$d3 << EOD
1.49982 0.276355568
1.58296 0.188901826
1.78765 0.125314804
2.10649 0.0803591936
2.55187 0.0473971518
3.11116 0.0256267634
4.21044 0.0131973103
5.68821 0.00669030642
EOD
set terminal svg size 960,420 dynamic font 'sans,12'
set output 'docs/results/plots/compare_closeup_1000000_256_lights_straight.svg'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 6.14656, graph 0 to 6.14656, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 6.14656, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 6.14656, graph 0 to 6.14656, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 6.14656, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set terminal pngcairo size 960,420 font 'sans,10'
set output 'docs/results/plots/compare_closeup_1000000_256_lights_straight.png'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 6.14656, graph 0 to 6.14656, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 6.14656, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 6.14656, graph 0 to 6.14656, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 6.14656, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
