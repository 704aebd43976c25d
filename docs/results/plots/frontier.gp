$d0 << EOD
0.166346 0.0308958
0.159586 0.0150537
0.164922 0.00813772
0.210759 0.00530062
0.278834 0.00415124
EOD
$d1 << EOD
0.217143 0.0353044
0.200545 0.0145123
0.207526 0.00717626
0.272835 0.0046154
0.361407 0.00373258
EOD
$d2 << EOD
0.658017 0.0557829
0.503334 0.0242436
0.461056 0.0105378
0.563344 0.00583352
0.747606 0.00455378
EOD
$d3 << EOD
3.65559 0.0734806
2.81644 0.0421404
2.42806 0.0178216
3.31544 0.00837177
3.44442 0.00601978
EOD
$d4 << EOD
0.160205 0.0320711
0.153035 0.0159357
0.159078 0.00866422
0.203003 0.00569506
0.2723 0.00440722
EOD
$d5 << EOD
0.203764 0.0316565
0.190552 0.0124265
0.192873 0.00669466
0.25576 0.00443569
0.357762 0.00353853
EOD
$d6 << EOD
0.65627 0.0421636
0.483718 0.0172422
0.419388 0.00805138
0.513955 0.00494962
0.710835 0.00395311
EOD
$d7 << EOD
3.61389 0.0603472
2.80358 0.0288644
2.30686 0.0123869
3.1682 0.0064672
3.33634 0.00492662
EOD
set grid
set key top left
set xlabel 'LMM total time s'
set ylabel 'RMSE against RRTA'
set logscale x
set logscale y
set arrow from 0.473828, graph 0 to 0.473828, graph 1 nohead lw 2 dt 2
set label 'RRTA time' at 0.473828, graph 0.95 offset 0.5,0
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/frontier.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 4', $d4 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1', $d5 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1.5', $d6 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 2.5', $d7 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 4'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/frontier.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 4', $d4 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1', $d5 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1.5', $d6 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 2.5', $d7 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 4'
set output
