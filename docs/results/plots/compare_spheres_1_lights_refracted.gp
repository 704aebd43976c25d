$d0 << EOD
0.177997 0.0511404
0.182151 0.0733728
0.202678 0.0360583
0.204647 0.0436139
0.215679 0.0678661
0.253 0.0298573
0.348504 0.0250541
0.465589 0.020994
0.488841 0.03361
0.510552 0.0486933
0.675674 0.0757238
0.837565 0.0237331
EOD
$d1 << EOD
EOD
$d2 << EOD
0.177997 0.469676484
0.182151 0.65737052
0.202678 0.316146169
0.204647 0.397844191
0.215679 0.592499789
0.253 0.261040993
0.348504 0.223316368
0.465589 0.185802583
0.488841 0.287480434
0.510552 0.429996512
0.675674 0.67445237
0.837565 0.205249361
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
set arrow from 1.16478, graph 0 to 1.16478, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.16478, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 1.16478, graph 0 to 1.16478, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.16478, graph 0.95 right offset -0.5,0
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
set arrow from 1.16478, graph 0 to 1.16478, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.16478, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 1.16478, graph 0 to 1.16478, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.16478, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
