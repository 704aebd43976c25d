$d0 << EOD
230400 0.129612
921600 0.541742
2073600 1.17709
8294400 4.41247
EOD
$d1 << EOD
230400 0.104621
921600 0.326546
2073600 0.68378
8294400 2.38303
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
