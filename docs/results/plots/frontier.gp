$d0 << EOD
0.207807 0.0308958
0.198828 0.0150537
0.206442 0.00813781
0.250776 0.00530062
0.306222 0.00415125
EOD
$d1 << EOD
0.319536 0.0353044
0.288742 0.0145123
0.292303 0.00717626
0.345418 0.0046154
0.442974 0.00373266
EOD
$d2 << EOD
0.933307 0.0557829
0.849141 0.0242436
0.694748 0.0105378
0.779547 0.00583352
1.00635 0.00455379
EOD
$d3 << EOD
3.2876 0.0734806
2.89236 0.0421404
2.17344 0.0178217
2.20802 0.00837177
2.58946 0.0060198
EOD
set grid
set key top left
set xlabel 'LMM total time s'
set ylabel 'RMSE against RRTA'
set logscale x
set logscale y
set arrow from 0.409342, graph 0 to 0.409342, graph 1 nohead lw 2 dt 2
set label 'RRTA time' at 0.409342, graph 0.95 offset 0.5,0
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/frontier.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 4'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/frontier.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 4'
set output
