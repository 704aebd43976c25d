$d0 << EOD
0.19152 0.0147884
0.198243 0.0309247
0.198628 0.00774653
0.224861 0.0111893
0.232696 0.0304069
0.24394 0.00577164
0.29931 0.00431305
0.350157 0.00324336
0.530115 0.00740298
0.578168 0.0163874
0.713673 0.00372621
0.742813 0.0411569
EOD
$d1 << EOD
0.469275 0.0472408
0.521344 0.0288327
0.607081 0.0189813
0.76686 0.0128984
0.986035 0.00771932
1.33245 0.00416683
EOD
$d2 << EOD
0.19152 0.0637132639
0.198243 0.193294594
0.198628 0.0310958036
0.224861 0.0568022007
0.232696 0.2274135
0.24394 0.0243884399
0.29931 0.0162227618
0.350157 0.0117558921
0.530115 0.0387873691
0.578168 0.10996363
0.713673 0.0154985161
0.742813 0.332908396
EOD
$d3 << EOD
0.469275 0.148110769
0.521344 0.0930986036
0.607081 0.0623035312
0.76686 0.0423782963
0.986035 0.0253679128
1.33245 0.0138492238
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
set arrow from 1.42161, graph 0 to 1.42161, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.42161, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 1.42161, graph 0 to 1.42161, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.42161, graph 0.95 right offset -0.5,0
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
set arrow from 1.42161, graph 0 to 1.42161, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.42161, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 1.42161, graph 0 to 1.42161, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.42161, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
