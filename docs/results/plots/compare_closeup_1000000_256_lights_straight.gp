$d0 << EOD
0.589767 0.0110157
0.648422 0.0200479
0.673153 0.00974641
0.731125 0.0174
0.767365 0.00573976
0.768783 0.004969
1.18566 0.0289552
1.35895 0.00686114
1.3592 0.0202238
1.36377 0.0106903
1.84739 0.0190025
2.18791 0.0646294
EOD
$d1 << EOD
1.4772 0.0389208
1.58563 0.0266256
1.75362 0.0173675
2.0345 0.0107153
2.40334 0.00618981
3.04381 0.0033012
4.09688 0.0016971
5.60036 0.000858125
EOD
$d2 << EOD
0.589767 0.0553113008
0.648422 0.0952056721
0.673153 0.0482043566
0.731125 0.0875817903
0.767365 0.0336205294
0.768783 0.0290801479
1.18566 0.21694815
1.35895 0.034614159
1.3592 0.116935025
1.36377 0.054932322
1.84739 0.126025791
2.18791 0.516007752
EOD
$d3 << EOD
1.4772 0.276355568
1.58563 0.188901826
1.75362 0.125314804
2.0345 0.0803591936
2.40334 0.0473971518
3.04381 0.0256267634
4.09688 0.0131973103
5.60036 0.00669030642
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
set arrow from 6.26355, graph 0 to 6.26355, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 6.26355, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 6.26355, graph 0 to 6.26355, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 6.26355, graph 0.95 right offset -0.5,0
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
set arrow from 6.26355, graph 0 to 6.26355, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 6.26355, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 6.26355, graph 0 to 6.26355, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 6.26355, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
