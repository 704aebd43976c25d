$d0 << EOD
992 0.155435
10082 0.209446
99002 0.275412
1013762 2.20534
9900002 2.04243
EOD
$d1 << EOD
992 0.119769
10082 0.16883
99002 0.32306
1013762 9.32331
9900002 17.3289
EOD
set grid
set key top left
set xlabel 'triangles'
set ylabel 'total time s'
set logscale x
set logscale y
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/triangles.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'RRTA', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/triangles.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'RRTA', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM'
set output
