$d0 << EOD
0.188508 0.0147884
0.196217 0.00774653
0.200033 0.0309247
0.218779 0.0111893
0.229868 0.0304069
0.233837 0.00577164
0.300755 0.00431305
0.342172 0.00324336
0.518544 0.00740298
0.563417 0.0163874
0.691392 0.00372621
0.724244 0.0411569
EOD
$d1 << EOD
0.471172 0.0472408
0.52588 0.0288327
0.611056 0.0189813
0.762815 0.0128984
0.976389 0.00771932
1.31356 0.00416683
EOD
$d2 << EOD
0.188508 0.0637132639
0.196217 0.0310958036
0.200033 0.193294594
0.218779 0.0568022007
0.229868 0.2274135
0.233837 0.0243884399
0.300755 0.0162227618
0.342172 0.0117558921
0.518544 0.0387873691
0.563417 0.10996363
0.691392 0.0154985161
0.724244 0.332908396
EOD
$d3 << EOD
0.471172 0.148110769
0.52588 0.0930986036
0.611056 0.0623035312
0.762815 0.0423782963
0.976389 0.0253679128
1.31356 0.0138492238
EOD
set terminal svg size 960,420 dynamic font 'sans,12'
set output 'docs/results/plots/compare_spheres_64_lights_straight.svg'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 1.40464, graph 0 to 1.40464, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.40464, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 1.40464, graph 0 to 1.40464, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.40464, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set terminal pngcairo size 960,420 font 'sans,10'
set output 'docs/results/plots/compare_spheres_64_lights_straight.png'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 1.40464, graph 0 to 1.40464, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.40464, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 1.40464, graph 0 to 1.40464, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.40464, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
