$d0 << EOD
0.168131 0.0308958
0.168099 0.0150537
0.180317 0.00813772
0.231746 0.00530062
0.346625 0.00415124
EOD
$d1 << EOD
0.245532 0.0353044
0.238058 0.0145123
0.254849 0.00717626
0.335673 0.0046154
0.522903 0.00373258
EOD
$d2 << EOD
0.774978 0.0557829
0.637621 0.0242436
0.616143 0.0105378
0.720975 0.00583352
1.11505 0.00455378
EOD
$d3 << EOD
3.01468 0.0734806
2.28343 0.0421404
1.95017 0.0178216
2.84861 0.00837177
3.08624 0.00601978
EOD
set grid
set key top left
set xlabel 'LMM total time s'
set ylabel 'RMSE against RRTA'
set logscale x
set logscale y
set arrow from 0.438364, graph 0 to 0.438364, graph 1 nohead lw 2 dt 2
set label 'RRTA time' at 0.438364, graph 0.95 offset 0.5,0
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/frontier.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 4'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/frontier.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM mean, kl = 4'
set output
