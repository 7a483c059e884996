# Figure 2 of the fragsim study report: fig02_energy
# Written by fragsim's report generator. Re-plot with: gnuplot fig02_energy.gp
# (run in this folder; writes fig02_energy.svg and fig02_energy.png)
# Data: data/fig02_energy.csv (columns: 1=eta 2=E_R_mean 3=E_R_se 4=E0_minus_ER_mean 5=E0_minus_ER_se 6=E_0_mean)
set encoding utf8
set datafile separator comma
set datafile columnheaders
# one datablock per curve, picked from the CSV
set table $d1
plot "data/fig02_energy.csv" using 1:2:3 with table
set table $d2
plot "data/fig02_energy.csv" using 1:4:5 with table
set table $d3
plot "data/fig02_energy.csv" using 1:6 with table
unset table
set datafile separator whitespace
set datafile nocolumnheaders
set grid lc rgb "#dddddd" lw 1
set border lc rgb "#333333"
set key box lc rgb "#bbbbbb" opaque samplen 2.5 spacing 1.1
set samples 500
set mxtics
set mytics
set logscale y
set format y "10^{%L}"
set xlabel "η"
set ylabel "energy (erg)"
set key outside right top
set title "Energies against η"
set terminal svg size 900,600 font "sans,16" enhanced background "#ffffff"
set output "fig02_energy.svg"
plot \
  $d1 using 1:2:3 with yerrorlines lw 2 pt 7 ps 0.9 lc rgb "#2166ac" title "E_R", \
  $d2 using 1:2:3 with yerrorlines lw 2 pt 5 ps 0.9 lc rgb "#1b7837" title "E_0 − E_R", \
  $d3 using 1:2 with lines lw 2 lc rgb "#222222" title "E_0", \
  1437850.877027102 with lines dt 2 lw 2 lc rgb "#b2182b" title "E_s = 1.44×10^{6} erg", \
  5818934570.966114 with lines dt 3 lw 2 lc rgb "#762a83" title "E_b = 5.82×10^{9} erg"
set terminal pngcairo size 900,600 font "sans,15" enhanced background "#ffffff"
set output "fig02_energy.png"
replot
set output
