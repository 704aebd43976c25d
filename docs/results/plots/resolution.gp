$d0 << EOD
57600 0.0284569
230400 0.110831
921600 0.458415
2073600 1.00155
EOD
$d1 << EOD
57600 0.0388189
230400 0.0955558
921600 0.308059
2073600 0.661105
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
