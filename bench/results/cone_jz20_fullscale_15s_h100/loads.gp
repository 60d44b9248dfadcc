# Written by icedem. Re-run (or edit, then re-run) in this folder:  gnuplot loads.gp
set terminal pngcairo noenhanced size 1200,750 font 'Sans,11'
set output 'loads.png'
set datafile separator comma
set title 'ice load on the cone'
set xlabel 'time [s]'
set ylabel 'force on the cone [N]'
set grid
set key top left
plot 'loads.csv' skip 1 using 1:2 with lines lw 2 title 'Fx', \
     'loads.csv' skip 1 using 1:4 with lines lw 2 title 'Fz'
