$d0 << EOD
0.577053 0.0137454
0.60805 0.00771091
0.624781 0.0211883
0.829338 0.00545546
0.911426 0.0107939
0.983595 0.0134763
0.986126 0.00660858
1.19814 0.00449006
2.13819 0.0119231
2.20397 0.00795455
2.25637 0.0189535
2.66837 0.00540631
EOD
$d1 << EOD
0.531045 0.055676
0.642016 0.0311989
0.848912 0.0182527
1.17951 0.0108829
EOD
$d2 << EOD
0.577053 0.0329533003
0.60805 0.0202771546
0.624781 0.0504702883
0.829338 0.0141118036
0.911426 0.0280701265
0.983595 0.0387730577
0.986126 0.0191708633
1.19814 0.0128632811
2.13819 0.0337403319
2.20397 0.023496936
2.25637 0.0568302736
2.66837 0.0157725711
EOD
$d3 << EOD
0.531045 0.116291014
0.642016 0.065699239
0.848912 0.0381575681
1.17951 0.0223082496
EOD
set terminal svg size 960,420 dynamic font 'sans,12'
set output 'docs/results/plots/compare_wuson_straight.svg'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 1.20075, graph 0 to 1.20075, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.20075, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 1.20075, graph 0 to 1.20075, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.20075, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set terminal pngcairo size 960,420 font 'sans,10'
set output 'docs/results/plots/compare_wuson_straight.png'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 1.20075, graph 0 to 1.20075, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.20075, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 1.20075, graph 0 to 1.20075, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 1.20075, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
