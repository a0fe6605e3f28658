# Frame time against fractal iterations (written by sdfc bench; run gnuplot on it to redraw)
set terminal pngcairo size 900,560 font ',11' noenhanced
set output 'frames_fractal.png'
set datafile separator ','
set key top left
set grid
set xlabel 'fractal iterations'
set ylabel 'frame time, ms (median; bars: min to max)'
set title 'sdfc bench: fractal, generated shader vs hand-written seed-style baseline'
plot 'frames.csv' every ::1 using (strcol(1) eq 'fractal' && $2 == 900 ? $3 : 1/0):4:5:6 with yerrorlines title 'generated 900x900', \
     'frames.csv' every ::1 using (strcol(1) eq 'fractal' && $2 == 900 ? $3 : 1/0):7:8:9 with yerrorlines title 'baseline 900x900', \
     'frames.csv' every ::1 using (strcol(1) eq 'fractal' && $2 == 300 ? $3 : 1/0):4:5:6 with yerrorlines title 'generated 300x300', \
     'frames.csv' every ::1 using (strcol(1) eq 'fractal' && $2 == 300 ? $3 : 1/0):7:8:9 with yerrorlines title 'baseline 300x300'
