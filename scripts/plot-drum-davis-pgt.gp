# repose angle against liquid content: washino beside davis-pgt + rabinovich + washino
# gnuplot -e "out='docs/img/drum-davis-pgt.png'; washino='WASHINO/study.csv'; davis='DAVIS/study.csv'" scripts/plot-drum-davis-pgt.gp
set terminal pngcairo size 900,420 font 'Sans,11' noenhanced
set output out
set datafile separator ','
set border lw 1.2
set grid xtics ytics lc rgb '#d0d0d0'
set key top right box opaque
set xlabel 'liquid content (liquid volume / solid volume, -)'
set ylabel 'dynamic repose angle (deg)'
set xrange [-0.001:0.022]
set yrange [0:45]
set title 'Rotating drum R = 15 mm, 194 beads d = 2 mm, 3 rad/s: mean over 0.24-0.4 s, bars +- std over time'
plot washino using ($1-0.00015):2:3 skip 1 with yerrorbars pt 7 ps 1.3 lw 1.5 lc rgb '#0072B2' title 'washino (dt 8e-6 s)', \
     davis using ($1+0.00015):2:3 skip 1 with yerrorbars pt 5 ps 1.3 lw 1.5 lc rgb '#D55E00' title 'davis-pgt + rabinovich, washino bridge (dt 1.7e-7 s)'
