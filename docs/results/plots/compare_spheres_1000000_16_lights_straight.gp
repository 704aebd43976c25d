$d0 << EOD
0.427327 0.0291397
0.435216 0.0548585
0.488214 0.0201449
0.499499 0.0592939
0.513664 0.0268954
0.604464 0.0181423
0.661877 0.0123991
0.884961 0.0113898
0.992117 0.0300951
1.04544 0.0662279
1.21301 0.0185749
1.86277 0.0127601
EOD
$d1 << EOD
0.247574 0.0976112
0.271941 0.0655501
0.320843 0.0411024
0.403508 0.0234256
EOD
$d2 << EOD
0.427327 0.116268224
0.435216 0.217954812
0.488214 0.0853456502
0.499499 0.268389828
0.513664 0.123314638
0.604464 0.0771039558
0.661877 0.0537678343
0.884961 0.0497641437
0.992117 0.143645745
1.04544 0.298230783
1.21301 0.0784851578
1.86277 0.0549250398
EOD
$d3 << EOD
0.247574 0.349200515
0.271941 0.232782517
0.320843 0.148172197
0.403508 0.0851977112
EOD
set terminal svg size 960,420 dynamic font 'sans,12'
set output 'docs/results/plots/compare_spheres_1000000_16_lights_straight.svg'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 0.481173, graph 0 to 0.481173, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.481173, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 0.481173, graph 0 to 0.481173, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.481173, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set terminal pngcairo size 960,420 font 'sans,10'
set output 'docs/results/plots/compare_spheres_1000000_16_lights_straight.png'
set multiplot layout 1,2
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'RMSE against exact RRTA'
set title 'RMSE'
set arrow from 0.481173, graph 0 to 0.481173, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.481173, graph 0.95 right offset -0.5,0
plot $d0 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d1 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset arrow
unset label
set grid
set key below
set logscale xy
set xlabel 'total time s'
set ylabel 'relative RMSE against exact RRTA'
set title 'relative RMSE'
set arrow from 0.481173, graph 0 to 0.481173, graph 1 nohead dt 2 lc rgb 'black'
set label 'exact RRTA' at 0.481173, graph 0.95 right offset -0.5,0
plot $d2 using 1:2 with points lw 2 pt 7 title 'LMM (h, kl)', $d3 using 1:2 with linespoints lw 2 pt 7 title 'RRTA, K sampled lights'
unset multiplot
set output
