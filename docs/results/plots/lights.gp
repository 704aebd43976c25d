$d0 << EOD
1 0.165606
4 0.257101
16 0.576842
64 1.7278
256 5.85123
EOD
$d1 << EOD
1 0.307116
4 0.315991
16 0.410032
64 0.476282
256 0.996341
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
