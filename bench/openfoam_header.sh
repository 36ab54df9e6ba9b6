# Sourced by the OpenFOAM case generators (bench/openfoam_*/make_case.sh): header CLASS OBJECT
# prints the FoamFile block every OpenFOAM dictionary opens with.
header() {
  cat <<H
FoamFile
{
    version 2.0;
    format ascii;
    class $1;
    object $2;
}
H
}
