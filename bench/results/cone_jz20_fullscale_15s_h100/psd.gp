# Written by icedem. Re-run (or edit, then re-run) in this folder:  gnuplot psd.gp
set terminal pngcairo noenhanced size 1200,750 font 'Sans,11'
set output 'psd.png'
set datafile separator comma
set title 'power spectral density of the horizontal load'
set xlabel 'frequency [Hz]'
set ylabel 'PSD [N^2/Hz]'
set grid
set key top left
set logscale y
plot 'psd.csv' skip 1 using 1:2 with lines lw 2 title 'Welch PSD of -Fx'
