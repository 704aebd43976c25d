$d0 << EOD
992 0.162792
10082 0.218137
99002 0.290463
1013762 0.507185
9900002 2.24543
EOD
$d1 << EOD
992 0.103589
10082 0.125263
99002 0.248429
1013762 1.31502
9900002 12.8678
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
