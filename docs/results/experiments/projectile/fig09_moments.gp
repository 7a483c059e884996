# Figure 9 of the fragsim study report: fig09_moments
# Written by fragsim's report generator. Re-plot with: gnuplot fig09_moments.gp
# (run in this folder; writes fig09_moments.svg and fig09_moments.png)
# Data: data/fig09_moments.csv (columns: 1=k 2=x 3=y 4=used)
set encoding utf8
set datafile separator comma
set datafile columnheaders
# one datablock per curve, picked from the CSV
set table $d1
plot "data/fig09_moments.csv" using 2:3:1 with table if (abs($1 - (3)) <= 1e-9 * abs(3) + 1e-300)
set table $d2
plot "data/fig09_moments.csv" using 2:3:1 with table if (abs($1 - (5)) <= 1e-9 * abs(5) + 1e-300)
unset table
set datafile separator whitespace
set datafile nocolumnheaders
set grid lc rgb "#dddddd" lw 1
set border lc rgb "#333333"
set key box lc rgb "#bbbbbb" opaque samplen 2.5 spacing 1.1
set samples 500
set mxtics
set mytics
fm0(x) = (x >= 66.463213843532259 && x <= 664.63213840000003) ? exp(1.3170856525934909) * x**(1.8226592194445268) : NaN
fm1(x) = (x >= 66.463213843532259 && x <= 664.63213840000003) ? exp(4.9111458143442732) * x**(3.32326447041335) : NaN
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set xlabel "M_2/M_1"
set ylabel "M_k/M_1"
set key top left font ",13"
set title "Moment scatter"
set terminal svg size 900,600 font "sans,16" enhanced background "#ffffff"
set output "fig09_moments.svg"
plot \
  $d1 using 1:2 with points pt 7 ps 0.55 lc rgb "#2166ac" title "k = 3", \
  fm0(x) with lines lw 2.5 lc rgb "#2166ac" title "slope 1.823 ± 0.019 (n = 47)", \
  $d2 using 1:2 with points pt 5 ps 0.55 lc rgb "#1b7837" title "k = 5", \
  fm1(x) with lines lw 2.5 lc rgb "#1b7837" title "slope 3.323 ± 0.070 (n = 47)"
set terminal pngcairo size 900,600 font "sans,15" enhanced background "#ffffff"
set output "fig09_moments.png"
replot
set output
