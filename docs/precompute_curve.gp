set terminal svg size 900,600 dynamic
set output 'precompute_curve.svg'
set datafile separator ','
set logscale xy
set xlabel 'tetrahedra'
set ylabel 'wall clock (s)'
set key top left
set grid
set title 'stvkc precompute: time against mesh size (log-log)'
plot 'precompute_curve.csv' skip 1 using (column(3) == 30 ? column(2) : 1/0):4 with linespoints title 'total, r = 30', \
     'precompute_curve.csv' skip 1 using (column(3) == 30 ? column(2) : 1/0):8 with linespoints title 'K0 factorization, r = 30', \
     'precompute_curve.csv' skip 1 using (column(3) == 30 ? column(2) : 1/0):10 with linespoints title 'basis, r = 30', \
     'precompute_curve.csv' skip 1 using (column(3) == 30 ? column(2) : 1/0):15 with linespoints title 'coefficients, r = 30', \
     'precompute_curve.csv' skip 1 using (column(3) == 60 ? column(2) : 1/0):4 with linespoints title 'total, r = 60', \
     'precompute_curve.csv' skip 1 using (column(3) == 60 ? column(2) : 1/0):8 with linespoints title 'K0 factorization, r = 60', \
     'precompute_curve.csv' skip 1 using (column(3) == 60 ? column(2) : 1/0):10 with linespoints title 'basis, r = 60', \
     'precompute_curve.csv' skip 1 using (column(3) == 60 ? column(2) : 1/0):15 with linespoints title 'coefficients, r = 60'
