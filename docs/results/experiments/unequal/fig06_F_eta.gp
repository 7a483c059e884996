# Figure 6 of the fragsim study report: fig06_F_eta
# Written by fragsim's report generator. Re-plot with: gnuplot fig06_F_eta.gp
# (run in this folder; writes fig06_F_eta.svg and fig06_F_eta.png)
# Data: data/fig06_F_eta.csv (columns: 1=eta 2=m 3=F 4=count)
set encoding utf8
set datafile separator comma
set datafile columnheaders
# one datablock per curve, picked from the CSV
set table $d1
plot "data/fig06_F_eta.csv" using 2:3:1 with table if (abs($1 - (0.29999999999999999)) <= 1e-9 * abs(0.29999999999999999) + 1e-300)
set table $d2
plot "data/fig06_F_eta.csv" using 2:3:1 with table if (abs($1 - (0.59999999999999998)) <= 1e-9 * abs(0.59999999999999998) + 1e-300)
set table $d3
plot "data/fig06_F_eta.csv" using 2:3:1 with table if (abs($1 - (0.80000000000000004)) <= 1e-9 * abs(0.80000000000000004) + 1e-300)
set table $d4
plot "data/fig06_F_eta.csv" using 2:3:1 with table if (abs($1 - (1)) <= 1e-9 * abs(1) + 1e-300)
set table $d5
plot "data/fig06_F_eta.csv" using 2:3:1 with table if (abs($1 - (1.5)) <= 1e-9 * abs(1.5) + 1e-300)
unset table
set datafile separator whitespace
set datafile nocolumnheaders
set grid lc rgb "#dddddd" lw 1
set border lc rgb "#333333"
set key box lc rgb "#bbbbbb" opaque samplen 2.5 spacing 1.1
set samples 500
set mxtics
set mytics
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set xlabel "fragment mass m (g)"
set ylabel "F(m)"
set key top right
set title "F(m; η)"
set terminal svg size 900,600 font "sans,16" enhanced background "#ffffff"
set output "fig06_F_eta.svg"
plot \
  $d1 using 1:2 with linespoints lw 1.6 pt 7 ps 0.6 lc rgb "#6baed6" title "η = 0.3 (< η_c)", \
  $d2 using 1:2 with linespoints lw 1.6 pt 5 ps 0.6 lc rgb "#f46d43" title "η = 0.6 (> η_c)", \
  $d3 using 1:2 with linespoints lw 1.6 pt 9 ps 0.6 lc rgb "#c54931" title "η = 0.8 (> η_c)", \
  $d4 using 1:2 with linespoints lw 1.6 pt 11 ps 0.6 lc rgb "#96241f" title "η = 1 (> η_c)", \
  $d5 using 1:2 with linespoints lw 1.6 pt 13 ps 0.6 lc rgb "#67000d" title "η = 1.5 (> η_c)"
set terminal pngcairo size 900,600 font "sans,15" enhanced background "#ffffff"
set output "fig06_F_eta.png"
replot
set output
