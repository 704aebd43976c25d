$d0 << EOD
0.322391 0.0308958
0.298968 0.0150537
0.307042 0.00813772
0.376817 0.00530062
0.495273 0.00415124
EOD
$d1 << EOD
0.492237 0.0353044
0.429155 0.0145123
0.429223 0.00717626
0.524924 0.0046154
0.71938 0.00373258
EOD
$d2 << EOD
1.49267 0.0557829
1.3341 0.0242436
0.997678 0.0105378
1.13988 0.00583352
1.64238 0.00455378
EOD
$d3 << EOD
5.51087 0.0734806
4.60413 0.0421404
3.21039 0.0178216
4.38044 0.00837177
4.60173 0.00601978
EOD
set grid
set key top left
set xlabel 'LMM total time s'
set ylabel 'RMSE against RRTA'
set logscale x
set logscale y
set arrow from 0.728217, graph 0 to 0.728217, graph 1 nohead lw 2 dt 2
set label 'RRTA time' at 0.728217, graph 0.95 offset 0.5,0
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/frontier.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 4'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/frontier.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 4'
set output
