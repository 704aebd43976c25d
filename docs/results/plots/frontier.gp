$d0 << EOD
0.160025 0.0308958
0.155342 0.0150537
0.159689 0.00813772
0.206396 0.00530062
0.284396 0.00415124
EOD
$d1 << EOD
0.203361 0.0353044
0.191045 0.0145123
0.198601 0.00717626
0.259769 0.0046154
0.356302 0.00373258
EOD
$d2 << EOD
0.648983 0.0557829
0.474782 0.0242436
0.421235 0.0105378
0.517434 0.00583352
0.723811 0.00455378
EOD
$d3 << EOD
3.22929 0.0734806
2.41711 0.0421404
1.96612 0.0178216
2.87296 0.00837177
3.02816 0.00601978
EOD
$d4 << EOD
0.161561 0.0320711
0.156419 0.0159357
0.160628 0.00866422
0.206719 0.00569506
0.275121 0.00440722
EOD
$d5 << EOD
0.210788 0.0316565
0.192641 0.0124265
0.19781 0.00669466
0.263757 0.00443569
0.360455 0.00353853
EOD
$d6 << EOD
0.667418 0.0421636
0.489665 0.0172422
0.426232 0.00805138
0.518962 0.00494962
0.731161 0.00395311
EOD
$d7 << EOD
3.31042 0.0603472
2.51025 0.0288644
2.01004 0.0123869
2.90546 0.0064672
3.07065 0.00492662
EOD
set grid
set key top left
set xlabel 'LMM total time s'
set ylabel 'RMSE against RRTA'
set logscale x
set logscale y
set arrow from 0.476589, graph 0 to 0.476589, graph 1 nohead lw 2 dt 2
set label 'RRTA time' at 0.476589, graph 0.95 offset 0.5,0
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/frontier.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 4', $d4 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1', $d5 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1.5', $d6 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 2.5', $d7 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 4'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/frontier.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 4', $d4 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1', $d5 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1.5', $d6 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 2.5', $d7 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 4'
set output
