$d0 << EOD
0.694341 0.0110157
0.744817 0.0200479
0.765921 0.00974641
0.811511 0.00573976
0.815123 0.0174
0.879792 0.004969
1.2678 0.0289552
1.43085 0.0202238
1.43333 0.0106903
1.5732 0.00686114
1.87253 0.0190025
2.19809 0.0646294
EOD
$d1 << EOD
1.45838 0.0389208
1.53985 0.0266256
1.72817 0.0173675
1.97865 0.0107153
2.36144 0.00618981
3.02263 0.0033012
4.08902 0.0016971
5.58075 0.000858125
EOD
$d2 << EOD
0.694341 0.0553113008
0.744817 0.0952056721
0.765921 0.0482043566
0.811511 0.0336205294
0.815123 0.0875817903
0.879792 0.0290801479
1.2678 0.21694815
1.43085 0.116935025
1.43333 0.054932322
1.5732 0.034614159
1.87253 0.126025791
2.19809 0.516007752
EOD
$d3 << EOD
1.45838 0.276355568
1.53985 0.188901826
1.72817 0.125314804
1.97865 0.0803591936
2.36144 0.0473971518
3.02263 0.0256267634
4.08902 0.0131973103
5.58075 0.00669030642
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
set arrow from 6.14657, graph 0 to 6.14657, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 6.14657, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 6.14657, graph 0 to 6.14657, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 6.14657, graph 0.95 right offset -0.5,0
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
set arrow from 6.14657, graph 0 to 6.14657, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 6.14657, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 6.14657, graph 0 to 6.14657, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 6.14657, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
