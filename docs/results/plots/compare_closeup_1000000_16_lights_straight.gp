$d0 << EOD
0.495999 0.0140239
0.50196 0.0213571
0.516272 0.00794408
0.547882 0.0125687
0.563786 0.00696003
0.63179 0.0194806
0.633866 0.018628
0.830827 0.0281967
0.878914 0.00915574
1.06171 0.0123521
1.56557 0.0201733
1.93184 0.0646623
EOD
$d1 << EOD
0.39478 0.0380032
0.465221 0.0259585
0.596928 0.0164331
0.768126 0.00930956
EOD
$d2 << EOD
0.495999 0.0838584522
0.50196 0.11855969
0.516272 0.0546573874
0.547882 0.0758424683
0.563786 0.0480896039
0.63179 0.113593134
0.633866 0.108173934
0.830827 0.216358961
0.878914 0.0606974464
1.06171 0.0749535856
1.56557 0.146848561
1.93184 0.528278336
EOD
$d3 << EOD
0.39478 0.255755938
0.465221 0.173498703
0.596928 0.111181833
0.768126 0.0637811101
EOD
set terminal svg size 960,420 dynamic font 'sans,12'
set output 'docs/results/plots/compare_closeup_1000000_16_lights_straight.svg'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 0.882301, graph 0 to 0.882301, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.882301, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 0.882301, graph 0 to 0.882301, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.882301, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set terminal pngcairo size 960,420 font 'sans,10'
set output 'docs/results/plots/compare_closeup_1000000_16_lights_straight.png'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 0.882301, graph 0 to 0.882301, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.882301, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 0.882301, graph 0 to 0.882301, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.882301, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
