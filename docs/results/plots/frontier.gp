$d0 << EOD
0.192997 0.0308958
0.191724 0.0150537
0.205806 0.00813772
0.254939 0.00530062
0.338534 0.00415124
EOD
$d1 << EOD
0.274468 0.0353044
0.26882 0.0145123
0.289391 0.00717626
0.361481 0.0046154
0.482662 0.00373258
EOD
$d2 << EOD
0.847378 0.0557829
0.697759 0.0242436
0.681373 0.0105378
0.777272 0.00583352
1.20013 0.00455378
EOD
$d3 << EOD
3.26986 0.0734806
2.49853 0.0421404
2.10019 0.0178216
3.10479 0.00837177
3.30925 0.00601978
EOD
$d4 << EOD
0.190806 0.0320711
0.192657 0.0159357
0.205665 0.00866422
0.258788 0.00569506
0.346421 0.00440722
EOD
$d5 << EOD
0.285568 0.0316565
0.278233 0.0124265
0.297265 0.00669466
0.378858 0.00443569
0.489174 0.00353853
EOD
$d6 << EOD
0.875128 0.0421636
0.723527 0.0172422
0.690711 0.00805138
0.795544 0.00494962
1.21963 0.00395311
EOD
$d7 << EOD
3.38056 0.0603472
2.6054 0.0288644
2.20669 0.0123869
3.2064 0.0064672
3.40048 0.00492662
EOD
set grid
set key top left
set xlabel 'LMM total time s'
set ylabel 'RMSE against RRTA'
set logscale x
set logscale y
set arrow from 0.489333, graph 0 to 0.489333, graph 1 nohead lw 2 dt 2
set label 'RRTA time' at 0.489333, graph 0.95 offset 0.5,0
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/frontier.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 4', $d4 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1', $d5 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1.5', $d6 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 2.5', $d7 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 4'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/frontier.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 4', $d4 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1', $d5 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1.5', $d6 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 2.5', $d7 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 4'
set output
