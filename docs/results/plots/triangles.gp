$d0 << EOD
992 0.140265
10082 0.192712
99002 0.264263
1013762 0.52435
9900002 2.20693
EOD
$d1 << EOD
992 0.0742957
10082 0.0912972
99002 0.185568
1013762 0.796373
9900002 5.89329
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
