$d0 << EOD
0.173947 0.0308958
0.16766 0.0150537
0.171049 0.00813772
0.219595 0.00530062
0.293752 0.00415124
EOD
$d1 << EOD
0.220966 0.0353044
0.206629 0.0145123
0.212059 0.00717626
0.282002 0.0046154
0.421327 0.00373258
EOD
$d2 << EOD
0.685804 0.0557829
0.512103 0.0242436
0.470245 0.0105378
0.562792 0.00583352
0.814322 0.00455378
EOD
$d3 << EOD
3.63758 0.0734806
2.85021 0.0421404
2.45556 0.0178216
3.37467 0.00837177
3.5092 0.00601978
EOD
$d4 << EOD
0.173112 0.0320711
0.166269 0.0159357
0.170046 0.00866422
0.218676 0.00569506
0.292446 0.00440722
EOD
$d5 << EOD
0.214653 0.0316565
0.202637 0.0124265
0.205698 0.00669466
0.279271 0.00443569
0.405222 0.00353853
EOD
$d6 << EOD
0.671026 0.0421636
0.49348 0.0172422
0.434118 0.00805138
0.52905 0.00494962
0.769087 0.00395311
EOD
$d7 << EOD
3.61614 0.0603472
2.8071 0.0288644
2.34706 0.0123869
3.25544 0.0064672
3.38701 0.00492662
EOD
set grid
set key top left
set xlabel 'LMM total time s'
set ylabel 'RMSE against RRTA'
set logscale x
set logscale y
set arrow from 0.479135, graph 0 to 0.479135, graph 1 nohead lw 2 dt 2
set label 'RRTA time' at 0.479135, graph 0.95 offset 0.5,0
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/frontier.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 4', $d4 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1', $d5 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1.5', $d6 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 2.5', $d7 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 4'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/frontier.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 4', $d4 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1', $d5 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 1.5', $d6 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 2.5', $d7 using 1:2 with linespoints lw 2 pt 7 title 'LMM smooth, kl = 4'
set output
