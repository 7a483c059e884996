# Figure 7 of the fragsim study report: fig07_F_etac_by_R
# Written by fragsim's report generator. Re-plot with: gnuplot fig07_F_etac_by_R.gp
# (run in this folder; writes fig07_F_etac_by_R.svg and fig07_F_etac_by_R.png)
# Data: data/fig07_F_etac_by_R.csv (columns: 1=R 2=m 3=F 4=count)
set encoding utf8
set datafile separator comma
set datafile columnheaders
# one datablock per curve, picked from the CSV
set table $d1
plot "data/fig07_F_etac_by_R.csv" using 2:3:1 with table if (abs($1 - (15)) <= 1e-9 * abs(15) + 1e-300)
unset table
set datafile separator whitespace
set datafile nocolumnheaders
set grid lc rgb "#dddddd" lw 1
set border lc rgb "#333333"
set key box lc rgb "#bbbbbb" opaque samplen 2.5 spacing 1.1
set samples 500
set mxtics
set mytics
set label 20 "no τ fit could be made" at graph 0.5, graph 0.92 center front textcolor rgb "#8a4b00"
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set xlabel "fragment mass m (g)"
set ylabel "F(m)"
set key top right
set title "F(m; η_c) for every R"
set terminal svg size 900,600 font "sans,16" enhanced background "#ffffff"
set output "fig07_F_etac_by_R.svg"
plot \
  $d1 using 1:2 with linespoints lw 1.6 pt 7 ps 0.6 lc rgb "#440154" title "R = 15 cm"
set terminal pngcairo size 900,600 font "sans,15" enhanced background "#ffffff"
set output "fig07_F_etac_by_R.png"
replot
set output
