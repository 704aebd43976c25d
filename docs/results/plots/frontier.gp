$d0 << EOD
0.0583 0.0309962
0.0571808 0.0151009
0.0658922 0.00808844
0.105083 0.00543897
EOD
$d1 << EOD
0.0913121 0.035205
0.0834394 0.0145482
0.0941978 0.00717585
0.150804 0.00463581
EOD
$d2 << EOD
0.261413 0.055769
0.245561 0.0242383
0.215162 0.0105116
0.313799 0.00585518
EOD
set grid
set key top left
set xlabel 'LMM total time s'
set ylabel 'RMSE against RRTA'
set logscale x
set logscale y
set arrow from 0.111023, graph 0 to 0.111023, graph 1 nohead lw 2 dt 2
set label 'RRTA time' at 0.111023, graph 0.95 offset 0.5,0
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/frontier.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 2.5'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/frontier.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 2.5'
set output
