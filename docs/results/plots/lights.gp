$d0 << EOD
1 0.202244
4 0.209146
16 0.432443
64 1.25399
256 4.50266
EOD
$d1 << EOD
1 0.265148
4 0.273918
16 0.30416
64 0.449759
256 1.15342
EOD
set grid
set key top left
set xlabel 'point lights'
set ylabel 'total time s (BVH + preprocess + render)'
set logscale x
set logscale y
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/lights.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'RRTA', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/lights.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'RRTA', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM'
set output
