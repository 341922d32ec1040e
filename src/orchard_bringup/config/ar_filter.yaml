# orchard_control ar_filter: AR(k) noise removal of the row errors
# (order chosen by Akaike's FPE; the paper found k = 4).
{}
