$d0 << EOD
1 0.123191
4 0.204597
16 0.440403
64 1.31607
256 5.35422
EOD
$d1 << EOD
1 0.241035
4 0.244768
16 0.299942
64 0.332144
256 0.724526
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
