$d0 << EOD
0.177074 0.0511404
0.183718 0.0733728
0.205495 0.0360583
0.206989 0.0436139
0.220136 0.0678661
0.255452 0.0298573
0.356193 0.0250541
0.47617 0.020994
0.487944 0.03361
0.511051 0.0486933
0.670259 0.0757238
0.833005 0.0237331
EOD
$d1 << EOD
EOD
$d2 << EOD
0.177074 0.469676484
0.183718 0.65737052
0.205495 0.316146169
0.206989 0.397844191
0.220136 0.592499789
0.255452 0.261040993
0.356193 0.223316368
0.47617 0.185802583
0.487944 0.287480434
0.511051 0.429996512
0.670259 0.67445237
0.833005 0.205249361
EOD
$d3 << EOD
EOD
set terminal svg size 960,420 dynamic font 'sans,12'
set output 'docs/results/plots/compare_spheres_1_lights_refracted.svg'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 1.1773, graph 0 to 1.1773, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.1773, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 1.1773, graph 0 to 1.1773, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.1773, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set terminal pngcairo size 960,420 font 'sans,10'
set output 'docs/results/plots/compare_spheres_1_lights_refracted.png'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 1.1773, graph 0 to 1.1773, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.1773, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 1.1773, graph 0 to 1.1773, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.1773, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
