mpc render latin1.bundle.json -o out.dot
