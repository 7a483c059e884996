# Figure 8 of the fragsim study report: fig08_M2M1_by_R
# Written by fragsim's report generator. Re-plot with: gnuplot fig08_M2M1_by_R.gp
# (run in this folder; writes fig08_M2M1_by_R.svg and fig08_M2M1_by_R.png)
# Data: data/fig08_M2M1_by_R.csv (columns: 1=R 2=eta 3=mean 4=se)
set encoding utf8
set datafile separator comma
set datafile columnheaders
# one datablock per curve, picked from the CSV
set table $d1
plot "data/fig08_M2M1_by_R.csv" using 2:3:4:1 with table if (abs($1 - (15)) <= 1e-9 * abs(15) + 1e-300)
unset table
set datafile separator whitespace
set datafile nocolumnheaders
set grid lc rgb "#dddddd" lw 1
set border lc rgb "#333333"
set key box lc rgb "#bbbbbb" opaque samplen 2.5 spacing 1.1
set samples 500
set mxtics
set mytics
set object 1 rect from 0.61069251268121905, graph 0 to 0.66813587497697036, graph 1 behind fillcolor rgb "#f4a582" fillstyle solid 0.30 noborder
set arrow 1 from 0.6394141938290947, graph 0 to 0.6394141938290947, graph 1 nohead dt 2 lw 1.5 lc rgb "#b2182b" front
set xlabel "η"
set ylabel "<M_2/M_1>"
set key top right
set autoscale xfix
set offsets graph 0.03, graph 0.03, graph 0.3, 0   # margins; headroom for the key
set yrange [0:*]   # a non-negative quantity
set title "<M_2/M_1> against η for every R"
set terminal svg size 900,600 font "sans,16" enhanced background "#ffffff"
set output "fig08_M2M1_by_R.svg"
plot \
  $d1 using 1:2:3 with yerrorlines lw 2 pt 7 ps 0.8 lc rgb "#440154" title "R = 15 cm", \
  NaN with lines dt 2 lw 1.5 lc rgb "#b2182b" title "η_c = 0.639 ± 0.029 (band: ± error)"
set terminal pngcairo size 900,600 font "sans,15" enhanced background "#ffffff"
set output "fig08_M2M1_by_R.png"
replot
set output
