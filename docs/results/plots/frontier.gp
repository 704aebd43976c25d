$d0 << EOD
0.191884 0.0308958
0.187323 0.0150537
0.205223 0.00813772
0.266634 0.00530062
0.366635 0.00415124
EOD
$d1 << EOD
0.272674 0.0353044
0.267579 0.0145123
0.289631 0.00717626
0.383649 0.0046154
0.564618 0.00373258
EOD
$d2 << EOD
0.84515 0.0557829
0.694679 0.0242436
0.668166 0.0105378
0.802063 0.00583352
1.15101 0.00455378
EOD
$d3 << EOD
3.25097 0.0734806
2.4659 0.0421404
2.11726 0.0178216
3.05872 0.00837177
3.25232 0.00601978
EOD
$d4 << EOD
0.192874 0.0320711
0.190547 0.0159357
0.2085 0.00866422
0.269935 0.00569506
0.364179 0.00440722
EOD
$d5 << EOD
0.280691 0.0316565
0.272534 0.0124265
0.300206 0.00669466
0.391377 0.00443569
0.558155 0.00353853
EOD
$d6 << EOD
0.871114 0.0421636
0.729912 0.0172422
0.693353 0.00805138
0.834175 0.00494962
1.18692 0.00395311
EOD
$d7 << EOD
3.36485 0.0603472
2.59506 0.0288644
2.23818 0.0123869
3.18555 0.0064672
3.35326 0.00492662
EOD
set grid
set key top left
set xlabel 'LMM total time s'
set ylabel 'RMSE against RRTA'
set logscale x
set logscale y
set arrow from 0.488933, graph 0 to 0.488933, graph 1 nohead lw 2 dt 2
set label 'RRTA time' at 0.488933, graph 0.95 offset 0.5,0
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/frontier.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 4', $d4 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1', $d5 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1.5', $d6 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 2.5', $d7 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 4'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/frontier.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 4', $d4 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1', $d5 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1.5', $d6 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 2.5', $d7 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 4'
set output
