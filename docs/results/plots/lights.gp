$d0 << EOD
1 0.134703
4 0.213524
16 0.448754
64 1.29622
256 4.62498
EOD
$d1 << EOD
1 0.275576
4 0.275269
16 0.312436
64 0.508113
256 1.18918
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
