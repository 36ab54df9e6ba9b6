! code_Saturne 6.0's own version of this routine stops a run whose boundary conditions come from
! neither its GUI nor this routine; coflux sets them in cs_user_boundary_conditions.c, so this one
! sets nothing.
subroutine cs_f_user_boundary_conditions &
 ( nvar, nscal, icodcl, itrifb, itypfb, izfppp, dt, rcodcl )

use mesh

implicit none

integer          nvar, nscal
integer          icodcl(nfabor,nvar)
integer          itrifb(nfabor), itypfb(nfabor)
integer          izfppp(nfabor)
double precision dt(ncelet)
double precision rcodcl(nfabor,nvar,3)

return
end subroutine cs_f_user_boundary_conditions
