# Figure 10 of the fragsim study report: fig10_beta
# Written by fragsim's report generator. Re-plot with: gnuplot fig10_beta.gp
# (run in this folder; writes fig10_beta.svg and fig10_beta.png)
# Data: data/fig10_beta.csv (columns: 1=d 2=y 3=used)
set encoding utf8
set datafile separator comma
set datafile columnheaders
# one datablock per curve, picked from the CSV
set table $d1
plot "data/fig10_beta.csv" using 1:2:3 with table if (abs($3 - (1)) <= 1e-9 * abs(1) + 1e-300)
set table $d2
plot "data/fig10_beta.csv" using 1:2:3 with table if (!(abs($3 - (1)) <= 1e-9 * abs(1) + 1e-300))
unset table
set datafile separator whitespace
set datafile nocolumnheaders
set grid lc rgb "#dddddd" lw 1
set border lc rgb "#333333"
set key box lc rgb "#bbbbbb" opaque samplen 2.5 spacing 1.1
set samples 500
set mxtics
set mytics
set label 20 "no β fit could be made" at graph 0.5, graph 0.92 center front textcolor rgb "#8a4b00"
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set xtics ("0.07" 0.070000000000000007, "0.08" 0.080000000000000002, "0.09" 0.089999999999999997, "0.1" 0.10000000000000001, "0.2" 0.20000000000000001, "0.3" 0.30000000000000004, "0.4" 0.40000000000000002)
set ytics ("0.6" 0.60000000000000009, "0.7" 0.70000000000000007, "0.8" 0.80000000000000004, "0.9" 0.90000000000000002, "1" 1)
set xlabel "|η − η_c|"
set ylabel "<M_{max}/M_{tot}>"
set key bottom left
set title "The β fit"
set terminal svg size 900,600 font "sans,16" enhanced background "#ffffff"
set output "fig10_beta.svg"
plot \
  $d1 using 1:2 with points pt 7 ps 1.1 lc rgb "#2166ac" title "in the fit window", \
  $d2 using 1:2 with points pt 6 ps 1.1 lc rgb "#777777" title "outside the window"
set terminal pngcairo size 900,600 font "sans,15" enhanced background "#ffffff"
set output "fig10_beta.png"
replot
set output
