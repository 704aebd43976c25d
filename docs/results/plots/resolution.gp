$d0 << EOD
230400 0.117618
921600 0.471964
2073600 1.07173
8294400 4.2288
EOD
$d1 << EOD
230400 0.0620433
921600 0.195559
2073600 0.407101
8294400 1.54958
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
