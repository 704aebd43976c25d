$d0 << EOD
0.151378 0.0200733
0.152641 0.0379319
0.153921 0.0141311
0.179397 0.00972789
0.187919 0.0115657
0.192212 0.0157469
0.206062 0.0358136
0.223622 0.00792256
0.40981 0.0128759
0.441657 0.00893234
0.503443 0.0205304
0.667177 0.0451511
EOD
$d1 << EOD
0.169712 0.0433386
0.198771 0.0232843
EOD
$d2 << EOD
0.151378 0.0857472449
0.152641 0.252458908
0.153921 0.0658449694
0.179397 0.0445223539
0.187919 0.0557313197
0.192212 0.0772492071
0.206062 0.275591364
0.223622 0.036270925
0.40981 0.0677767659
0.441657 0.0416151415
0.503443 0.133399025
0.667177 0.372873973
EOD
$d3 << EOD
0.169712 0.1278018
0.198771 0.070727576
EOD
set terminal svg size 960,420 dynamic font 'sans,12'
set output 'docs/results/plots/compare_spheres_4_lights_straight.svg'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 0.219929, graph 0 to 0.219929, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.219929, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 0.219929, graph 0 to 0.219929, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.219929, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set terminal pngcairo size 960,420 font 'sans,10'
set output 'docs/results/plots/compare_spheres_4_lights_straight.png'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 0.219929, graph 0 to 0.219929, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.219929, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 0.219929, graph 0 to 0.219929, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.219929, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
