$d0 << EOD
0.155082 0.0159357
0.158037 0.00866422
0.160349 0.0320711
0.189192 0.0124265
0.195459 0.00669466
0.204758 0.0316565
0.207379 0.00569506
0.261658 0.00443569
0.424142 0.00805138
0.481384 0.0172422
0.516612 0.00494962
0.663643 0.0421636
EOD
$d1 << EOD
0.231058 0.0465298
0.267846 0.0280475
0.33636 0.0180378
0.453873 0.0100815
EOD
$d2 << EOD
0.155082 0.0697132699
0.158037 0.0320159335
0.160349 0.20579553
0.189192 0.0635251131
0.195459 0.0254449013
0.204758 0.239052714
0.207379 0.024323466
0.261658 0.018608842
0.424142 0.039434883
0.481384 0.115042166
0.516612 0.0215975462
0.663643 0.342937312
EOD
$d3 << EOD
0.231058 0.143966663
0.267846 0.0902222256
0.33636 0.0584923927
0.453873 0.0326021472
EOD
set terminal svg size 960,420 dynamic font 'sans,12'
set output 'docs/results/plots/compare_spheres_16_lights_straight.svg'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 0.469178, graph 0 to 0.469178, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.469178, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 0.469178, graph 0 to 0.469178, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.469178, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set terminal pngcairo size 960,420 font 'sans,10'
set output 'docs/results/plots/compare_spheres_16_lights_straight.png'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 0.469178, graph 0 to 0.469178, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.469178, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 0.469178, graph 0 to 0.469178, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.469178, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
