$d0 << EOD
0.213879 0.0308958
0.215599 0.0150537
0.217834 0.00813772
0.273251 0.00530062
0.396873 0.00415124
EOD
$d1 << EOD
0.31298 0.0353044
0.297828 0.0145123
0.302986 0.00717626
0.393523 0.0046154
0.563315 0.00373258
EOD
$d2 << EOD
0.846133 0.0557829
0.753925 0.0242436
0.705681 0.0105378
0.805584 0.00583352
1.33967 0.00455378
EOD
$d3 << EOD
3.16798 0.0734806
2.49345 0.0421404
2.10842 0.0178216
3.40886 0.00837177
3.71257 0.00601978
EOD
set grid
set key top left
set xlabel 'LMM total time s'
set ylabel 'RMSE against RRTA'
set logscale x
set logscale y
set arrow from 0.498733, graph 0 to 0.498733, graph 1 nohead lw 2 dt 2
set label 'RRTA time' at 0.498733, graph 0.95 offset 0.5,0
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/frontier.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 4'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/frontier.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 4'
set output
