$d0 << EOD
0.220011 0.0308958
0.207822 0.0150537
0.214872 0.00813781
0.261012 0.00530062
0.323602 0.00415125
EOD
$d1 << EOD
0.345944 0.0353044
0.304909 0.0145123
0.311895 0.00717626
0.362114 0.0046154
0.470173 0.00373266
EOD
$d2 << EOD
1.00017 0.0557829
0.916422 0.0242436
0.738678 0.0105378
0.804248 0.00583352
1.08447 0.00455379
EOD
$d3 << EOD
3.47076 0.0734806
3.02623 0.0421404
2.30157 0.0178217
2.31016 0.00837177
2.73124 0.0060198
EOD
set grid
set key top left
set xlabel 'LMM total time s'
set ylabel 'RMSE against RRTA'
set logscale x
set logscale y
set arrow from 0.440035, graph 0 to 0.440035, graph 1 nohead lw 2 dt 2
set label 'RRTA time' at 0.440035, graph 0.95 offset 0.5,0
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/frontier.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 4'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/frontier.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 4'
set output
