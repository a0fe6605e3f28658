# Frame time against fractal iterations (written by sdfc bench; run gnuplot on it to redraw)
set terminal pngcairo size 1120,520 font ',11' noenhanced
set output 'frames_fractal.png'
set datafile separator ','
set key top left
set grid
set yrange [0:*]
set xlabel 'fractal iterations'
set ylabel 'frame time, ms (median; bars: min to max)'
set multiplot layout 1,2 title 'sdfc bench: fractal, generated shader vs hand-written seed-style baseline'
set title '900x900'
plot 'frames.csv' every ::1 using (strcol(1) eq 'fractal' && $2 == 900 ? $3 : 1/0):4:5:6 with yerrorlines lw 2 title 'generated', \
     'frames.csv' every ::1 using (strcol(1) eq 'fractal' && $2 == 900 ? $3 : 1/0):7:8:9 with yerrorlines lw 2 title 'baseline'
set title '300x300'
plot 'frames.csv' every ::1 using (strcol(1) eq 'fractal' && $2 == 300 ? $3 : 1/0):4:5:6 with yerrorlines lw 2 title 'generated', \
     'frames.csv' every ::1 using (strcol(1) eq 'fractal' && $2 == 300 ? $3 : 1/0):7:8:9 with yerrorlines lw 2 title 'baseline'
unset multiplot
