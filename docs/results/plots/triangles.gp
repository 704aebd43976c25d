$d0 << EOD
992 0.158387
10082 0.212976
99002 0.277525
1013762 0.50071
9900002 2.13315
EOD
$d1 << EOD
992 0.0674284
10082 0.0806373
99002 0.158029
1013762 0.728717
9900002 6.11605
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
