# Figure 11 of the fragsim study report: fig11_gamma
# Written by fragsim's report generator. Re-plot with: gnuplot fig11_gamma.gp
# (run in this folder; writes fig11_gamma.svg and fig11_gamma.png)
# Data: data/fig11_gamma.csv (columns: 1=d 2=y 3=used)
set encoding utf8
set datafile separator comma
set datafile columnheaders
# one datablock per curve, picked from the CSV
set table $d1
plot "data/fig11_gamma.csv" using 1:2:3 with table if (abs($3 - (1)) <= 1e-9 * abs(1) + 1e-300)
set table $d2
plot "data/fig11_gamma.csv" using 1:2:3 with table if (!(abs($3 - (1)) <= 1e-9 * abs(1) + 1e-300))
unset table
set datafile separator whitespace
set datafile nocolumnheaders
set grid lc rgb "#dddddd" lw 1
set border lc rgb "#333333"
set key box lc rgb "#bbbbbb" opaque samplen 2.5 spacing 1.1
set samples 500
set mxtics
set mytics
fexp(x) = (x >= 0.030365333574417834 && x <= 0.30365333574417835) ? exp(4.6596264438383068) * x**(-0.28495280210037677) : NaN
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set xtics ("0.05" 0.050000000000000003, "0.1" 0.10000000000000001, "0.2" 0.20000000000000001, "0.5" 0.5, "1" 1, "2" 2)
set ytics ("20" 20, "50" 50, "100" 100, "200" 200)
set xlabel "|η − η_c|"
set ylabel "<M_2/M_1>"
set key bottom left
set title "The γ fit"
set terminal svg size 900,600 font "sans,16" enhanced background "#ffffff"
set output "fig11_gamma.svg"
plot \
  $d1 using 1:2 with points pt 7 ps 1.1 lc rgb "#2166ac" title "in the fit window", \
  $d2 using 1:2 with points pt 6 ps 1.1 lc rgb "#777777" title "outside the window", \
  fexp(x) with lines lw 3 lc rgb "#d6604d" title "fit: γ = 0.285 ± 0.052 (n = 3)"
set terminal pngcairo size 900,600 font "sans,15" enhanced background "#ffffff"
set output "fig11_gamma.png"
replot
set output
