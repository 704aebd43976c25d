$d0 << EOD
230400 0.122896
921600 0.495693
2073600 1.10588
8294400 4.38318
EOD
$d1 << EOD
230400 0.0964626
921600 0.288445
2073600 0.610424
8294400 2.23413
EOD
set grid
set key top left
set xlabel 'pixels'
set ylabel 'total time s'
set logscale x
set logscale y
set terminal svg size 720,450 dynamic font 'sans,12'
set output 'docs/results/plots/resolution.svg'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'RRTA', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM'
set terminal pngcairo size 720,450 font 'sans,10'
set output 'docs/results/plots/resolution.png'
plot $d0 using 1:2 with linespoints lw 2 pt 7 title 'RRTA', $d1 using 1:2 with linespoints lw 2 pt 7 title 'LMM'
set output
