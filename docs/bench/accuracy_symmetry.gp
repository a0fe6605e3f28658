# Accuracy against time for symmetry (written by sdfc bench; run gnuplot on it to redraw)
set terminal pngcairo size 1200,560 font ',10' noenhanced
set output 'accuracy_symmetry.png'
set datafile separator ','
set multiplot layout 1,2 title 'sdfc bench: symmetry, GL frame time against error vs a double-precision reference'
set grid
set logscale y
set key top right font ',9'
set xlabel 'frame time, ms (median)'
set ylabel 'mean colour error (0-1)'
plot for [g in 'default epsilon max_steps normals step_scale grid'] 'accuracy.csv' every ::1 using (strcol(1) eq 'symmetry' && strcol(4) eq 'gl' && strcol(3) eq g ? $9 : 1/0):(column(18) > 1e-7 ? column(18) : 1e-7) with points pointsize 1.3 title g, \
     'accuracy_front_symmetry.csv' every ::1 using 2:(column(4) > 1e-7 ? column(4) : 1e-7) with lines lw 2 lc rgb 'black' title 'Pareto front (colour error)', \
     'accuracy_front_symmetry.csv' every ::1 using 2:(column(4) > 1e-7 ? column(4) : 1e-7):1 with labels left offset 0.6,0.6 font ',8' notitle
set ylabel 'hit-mask disagreement (share of pixels)'
plot for [g in 'default epsilon max_steps normals step_scale grid'] 'accuracy.csv' every ::1 using (strcol(1) eq 'symmetry' && strcol(4) eq 'gl' && strcol(3) eq g ? $9 : 1/0):(column(13) > 1e-7 ? column(13) : 1e-7) with points pointsize 1.3 title g, \
     'accuracy_front_symmetry.csv' every ::1 using 2:(column(3) > 1e-7 ? column(3) : 1e-7) with lines lw 2 lc rgb 'black' title 'Pareto front (colour error)', \
     'accuracy_front_symmetry.csv' every ::1 using 2:(column(3) > 1e-7 ? column(3) : 1e-7):1 with labels left offset 0.6,0.6 font ',8' notitle
unset multiplot
