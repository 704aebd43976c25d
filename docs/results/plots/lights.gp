$d0 << EOD
1 0.135425
4 0.22775
16 0.481685
64 1.40414
256 5.16688
EOD
$d1 << EOD
1 0.21714
4 0.204083
16 0.221938
64 0.27346
256 0.532756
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
