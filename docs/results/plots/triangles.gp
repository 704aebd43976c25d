$d0 << EOD
992 0.159859
10082 0.213944
99002 0.281218
1013762 0.49016
9900002 2.2844
EOD
$d1 << EOD
992 0.120755
10082 0.171038
99002 0.328315
1013762 1.48441
9900002 17.0496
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
