$d0 << EOD
0.21648 0.0308958
0.205068 0.0150537
0.20974 0.00813781
0.253719 0.00530062
0.320484 0.00415125
EOD
$d1 << EOD
0.337537 0.0353044
0.299547 0.0145123
0.301789 0.00717626
0.360476 0.0046154
0.474132 0.00373266
EOD
$d2 << EOD
0.992242 0.0557829
0.912402 0.0242436
0.731534 0.0105378
0.79891 0.00583352
1.0094 0.00455379
EOD
$d3 << EOD
3.44568 0.0734806
2.93764 0.0421404
2.30224 0.0178217
2.29981 0.00837177
2.69725 0.0060198
EOD
set grid
set key top left
set xlabel 'LMM total time s'
set ylabel 'RMSE against RRTA'
set logscale x
set logscale y
set arrow from 0.434459, graph 0 to 0.434459, graph 1 nohead lw 2 dt 2
set label 'RRTA time' at 0.434459, graph 0.95 offset 0.5,0
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/frontier.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 4'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/frontier.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 1.5', $d2 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 2.5', $d3 using 1:2 with linespoints lw 2 pt 7 title 'LMM, kl = 4'
set output
