#include "WallResuspension.H"
#include "WallDeposition.H"
#include "wallPolyPatch.H"
#include "turbulenceModel.H"
#include "meshTools.H"
#include "Pstream.H"
#include "IOField.H"
#include "calculatedFvPatchFields.H"
#include <chrono>
#include <algorithm>
#include <vector>
#include <numeric>

using namespace Foam::resuspension;

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

template<class CloudType>
const Foam::Enum<typename Foam::WallResuspension<CloudType>::releaseModeType>
Foam::WallResuspension<CloudType>::releaseModeTypeNames
({
    { releaseModeType::remove, "remove" },
    { releaseModeType::reentrain, "reentrain" },
});

template<class CloudType>
const Foam::word Foam::WallResuspension<CloudType>::hazardFieldName
(
    "resuspensionHazard"
);

template<class CloudType>
const Foam::word Foam::WallResuspension<CloudType>::noiseFieldName
(
    "resuspensionNoise"
);

namespace
{
    //- Random streams (seed, stream, origProc, origId, timeIndex)
    enum stream : uint64_t
    {
        adhesionStream = 1,     // log-normal adhesion, once per identity
        aeroStream = 2,         // quenched aerodynamic factor, once
        mechanismStream = 4,    // which mechanism fired ('all'), at release
        budgetStream = 5,       // hazard budget E = -ln xi, once
        noiseStream = 6,        // lognormal noise: Z of each step
        noiseStartStream = 7,   // lognormal noise: Y(0), once
        monolayerFace = 10,     // monolayer positions (seed, n)
        monolayerTriangle = 11,
        monolayerR1 = 12,
        monolayerR2 = 13
    };

    double seconds(std::chrono::steady_clock::time_point t0)
    {
        return std::chrono::duration<double>
        (
            std::chrono::steady_clock::now() - t0
        ).count();
    }
}


// * * * * * * * * * * * * * * * * Set-up  * * * * * * * * * * * * * * * * //

template<class CloudType>
void Foam::WallResuspension<CloudType>::readControls
(
    const checkedDictionary& cd
)
{
    const polyBoundaryMesh& bm = this->owner().mesh().boundaryMesh();

    if (!cd.found("patches"))
    {
        FatalIOErrorInFunction(cd.dict())
            << "Missing keyword 'patches': expected a list of wall patches"
            << " from " << bm.names() << exit(FatalIOError);
    }
    const wordList names(cd.dict().get<wordList>("patches"));
    if (names.empty())
    {
        FatalIOErrorInFunction(cd.dict())
            << "Keyword 'patches' is empty: expected at least one wall patch"
            << exit(FatalIOError);
    }
    patchIDs_.setSize(names.size());
    forAll(names, i)
    {
        const label patchi = bm.findPatchID(names[i]);
        if (patchi < 0)
        {
            FatalIOErrorInFunction(cd.dict())
                << "Keyword 'patches': unknown patch " << names[i]
                << ": expected wall patches from " << bm.names()
                << exit(FatalIOError);
        }
        if (!isA<wallPolyPatch>(bm[patchi]))
        {
            FatalIOErrorInFunction(cd.dict())
                << "Keyword 'patches': patch " << names[i] << " is of type "
                << bm[patchi].type() << ", expected a wall patch"
                << exit(FatalIOError);
        }
        if (SubList<label>(patchIDs_, i).found(patchi))
        {
            FatalIOErrorInFunction(cd.dict())
                << "Keyword 'patches': patch " << names[i] << " is listed"
                << " twice: expected each deposit patch once"
                << exit(FatalIOError);
        }
        patchIDs_[i] = patchi;
    }

    releaseMode_ = cd.enumerationOrDefault
    (
        releaseModeTypeNames, "releaseMode", releaseModeType::remove
    );
    maxReleaseProbability_ = cd.scalarInRangeOrDefault
    (
        "maxReleaseProbability", 0.2, 0, false, 1, false, "[-]"
    );
    maxHazardStep_ = -std::log1p(-maxReleaseProbability_);
    faceHistoryInterval_ = cd.scalarInRangeOrDefault
    (
        "faceHistoryInterval", 0, 0, true, unbounded, true, "[s]"
    );
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::readMonolayer
(
    const checkedDictionary& cd
)
{
    monolayer_ = cd.found("monolayer");
    if (!monolayer_) return;

    const checkedDictionary md(cd.dict().subDict("monolayer"));
    const polyBoundaryMesh& bm = this->owner().mesh().boundaryMesh();

    md.allow("patch");
    const word patchName(md.dict().get<word>("patch"));
    monolayerPatch_ = bm.findPatchID(patchName);
    if (monolayerPatch_ < 0 || !patchIDs_.found(monolayerPatch_))
    {
        FatalIOErrorInFunction(md.dict())
            << "Keyword 'patch' = " << patchName << ": expected one of the"
            << " deposit patches listed in 'patches'" << exit(FatalIOError);
    }
    monolayerN_ = md.wholeNumber("nParcels", 1, labelMax, "[-]");
    monolayerDiameter_ =
        md.scalarInRange("diameter", 0, false, unbounded, true, "[m]");
    monolayerNParticle_ =
        md.scalarInRange("nParticle", 0, false, unbounded, true, "[-]");
    monolayerHasBox_ = md.found("box");
    if (monolayerHasBox_)
    {
        const List<point> corners(md.dict().get<List<point>>("box"));
        if (corners.size() != 2 || cmptMin(corners[1] - corners[0]) <= 0)
        {
            FatalIOErrorInFunction(md.dict())
                << "Keyword 'box' must be ((xmin ymin zmin) (xmax ymax zmax))"
                << " with max > min in every component [m]"
                << exit(FatalIOError);
        }
        monolayerBox_ = boundBox(corners[0], corners[1]);
    }
    md.checkUnknown();
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::buildGeometry()
{
    const fvMesh& mesh = this->owner().mesh();
    const polyBoundaryMesh& bm = mesh.boundaryMesh();
    const label nSlots = patchIDs_.size();

    faceStart_.setSize(nSlots + 1);
    faceStart_[0] = 0;
    forAll(patchIDs_, slot)
    {
        faceStart_[slot + 1] = faceStart_[slot] + bm[patchIDs_[slot]].size();
    }
    const label nFaces = faceStart_[nSlots];
    inRegion_.setSize(nFaces, true);
    faceArea_.setSize(nFaces);
    faceCentre_.setSize(nFaces);
    faceNormal_.setSize(nFaces);
    faceCell_.setSize(nFaces);
    meshFace_.setSize(nFaces);
    faceCount_.setSize(nFaces, Zero);
    faceMass_.setSize(nFaces, Zero);
    for (scalarField* f : {&uTau_, &dragScale_, &liftScale_, &hazardRate_})
    {
        f->setSize(nFaces, Zero);
    }

    List<DynamicList<label>> cf(mesh.nCells());
    forAll(patchIDs_, slot)
    {
        const polyPatch& pp = bm[patchIDs_[slot]];
        forAll(pp, i)
        {
            const label f = faceStart_[slot] + i;
            faceArea_[f] = mag(pp.faceAreas()[i]);
            faceCentre_[f] = pp.faceCentres()[i];
            faceNormal_[f] = pp.faceNormals()[i];
            faceCell_[f] = pp.faceCells()[i];
            meshFace_[f] = pp.start() + i;
            cf[faceCell_[f]].append(f);
            if (monolayer_ && monolayerHasBox_ && pp.index() == monolayerPatch_)
            {
                inRegion_[f] = monolayerBox_.contains(pp.faceCentres()[i]);
            }
        }
    }
    cellDepositFaces_.setSize(mesh.nCells());
    forAll(cf, celli)
    {
        cellDepositFaces_[celli].transfer(cf[celli]);
    }
}


template<class CloudType>
Foam::label Foam::WallResuspension<CloudType>::slotOf(const label f) const
{
    return label
    (
        std::upper_bound(faceStart_.begin(), faceStart_.end(), f)
      - faceStart_.begin()
    ) - 1;
}


template<class CloudType>
Foam::fileName
Foam::WallResuspension<CloudType>::outputPropertiesPath() const
{
    return this->owner().outputProperties().objectPath();
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::checkSetUp() const
{
    const CloudType& cloud = this->owner();
    const fvMesh& mesh = cloud.mesh();
    const polyBoundaryMesh& bm = mesh.boundaryMesh();

    // The deposit patches must be where wallDeposition deposits
    const auto* wd =
        dynamic_cast<const WallDeposition<CloudType>*>(&cloud.patchInteraction());
    for (const label patchi : patchIDs_)
    {
        if (wd && !wd->deposits(patchi))
        {
            FatalIOErrorInFunction(this->coeffDict())
                << "Keyword 'patches': patch " << bm[patchi].name()
                << " is marked '" << wd->actionName(patchi) << "' by the"
                << " wallDeposition patch interaction model: expected"
                << " { type deposit; } there (parcels could not stay on it)"
                << exit(FatalIOError);
        }
    }
    if (!wd)
    {
        WarningInFunction
            << this->modelName() << ": the patch interaction model is "
            << cloud.patchInteraction().type() << ", not wallDeposition:"
            << " parcels hitting the deposit patches may not deposit" << endl;
    }

    // The monolayer's parcels must fit: not larger than the gap (error), nor
    // than the first cell (warning: the parcel's forces come from its face)
    if (!monolayer_) return;
    scalar minCell = GREAT;
    vector normal(Zero);
    for (label f = 0; f < faceCentre_.size(); ++f)
    {
        if (!inRegion_[f] || meshFace_[f] < bm[monolayerPatch_].start()
         || meshFace_[f] >= bm[monolayerPatch_].start() + bm[monolayerPatch_].size())
        {
            continue;
        }
        minCell = min
        (
            minCell,
            2*mag((faceCentre_[f] - mesh.C()[faceCell_[f]]) & faceNormal_[f])
        );
        normal = faceNormal_[f];
    }
    reduce(minCell, minOp<scalar>());
    reduce(normal, maxMagSqrOp<vector>());
    const boundBox& bb = mesh.bounds();
    const vector span(bb.span());
    const scalar gap =
        mag(normal.x())*span.x() + mag(normal.y())*span.y()
      + mag(normal.z())*span.z();
    if (monolayerDiameter_ >= gap)
    {
        FatalIOErrorInFunction(this->coeffDict().subDict("monolayer"))
            << "Keyword 'diameter' [m] = " << monolayerDiameter_
            << " is out of range: expected a value below the gap across"
            << " the domain normal to patch " << bm[monolayerPatch_].name()
            << " (" << gap << " m)" << exit(FatalIOError);
    }
    if (minCell < GREAT && monolayerDiameter_ > minCell)
    {
        WarningInFunction
            << this->modelName() << ": monolayer diameter "
            << monolayerDiameter_ << " m exceeds the first cell height "
            << minCell << " m on patch " << bm[monolayerPatch_].name()
            << ": the parcels feel the wall cell's shear only" << endl;
    }
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::createMonolayer()
{
    CloudType& cloud = this->owner();
    const fvMesh& mesh = cloud.mesh();
    const polyPatch& pp = mesh.boundaryMesh()[monolayerPatch_];
    const label slot = patchIDs_.find(monolayerPatch_);
    const label myProc = Pstream::myProcNo();
    const label nProcs = Pstream::nProcs();

    // Gather the region's faces of every processor, so that the sampling
    // below is the same whatever the decomposition
    List<List<point>> centres(nProcs);
    List<List<pointField>> points(nProcs);
    List<labelList> local(nProcs);
    {
        DynamicList<point> c;
        DynamicList<pointField> pts;
        DynamicList<label> l;
        forAll(pp, i)
        {
            if (!inRegion_[faceStart_[slot] + i]) continue;
            c.append(pp.faceCentres()[i]);
            pts.append(pp[i].points(mesh.points()));
            l.append(i);
        }
        centres[myProc] = c;
        points[myProc] = pts;
        local[myProc] = l;
    }
    Pstream::gatherList(centres); Pstream::scatterList(centres);
    Pstream::gatherList(points); Pstream::scatterList(points);
    Pstream::gatherList(local); Pstream::scatterList(local);

    // Canonical order: by face centre (x, then y, then z)
    struct faceRef { label proc; label k; };
    std::vector<faceRef> faces;
    forAll(centres, proci)
    {
        forAll(centres[proci], k) faces.push_back({proci, k});
    }
    std::sort
    (
        faces.begin(), faces.end(),
        [&](const faceRef& a, const faceRef& b)
        {
            const point& pa = centres[a.proc][a.k];
            const point& pb = centres[b.proc][b.k];
            if (pa.x() != pb.x()) return pa.x() < pb.x();
            if (pa.y() != pb.y()) return pa.y() < pb.y();
            return pa.z() < pb.z();
        }
    );
    if (faces.empty())
    {
        FatalErrorInFunction
            << "monolayer: no face of patch " << pp.name()
            << (monolayerHasBox_ ? " lies in the box" : " exists") << exit(FatalError);
    }

    // Fan triangles around the face centre; cumulative areas
    std::vector<scalar> cumArea(faces.size());
    scalar total = 0;
    for (size_t j = 0; j < faces.size(); ++j)
    {
        const point& c = centres[faces[j].proc][faces[j].k];
        const pointField& f = points[faces[j].proc][faces[j].k];
        forAll(f, t) total += 0.5*mag((f[t] - c) ^ (f[f.fcIndex(t)] - c));
        cumArea[j] = total;
    }

    const scalar radius = 0.5*monolayerDiameter_;
    const uint64_t seed = coeffs_.seed;
    label nMine = 0;
    for (label n = 0; n < monolayerN_; ++n)
    {
        const scalar a = uniform01(hashKey(seed, monolayerFace, n, 0, 0))*total;
        size_t j = std::upper_bound(cumArea.begin(), cumArea.end(), a)
            - cumArea.begin();
        j = std::min(j, faces.size() - 1);
        if (faces[j].proc != myProc) continue;

        const point& c = centres[faces[j].proc][faces[j].k];
        const pointField& f = points[faces[j].proc][faces[j].k];
        // pick a fan triangle by area, then a uniform point in it
        scalarField triA(f.size());
        forAll(f, t) triA[t] = 0.5*mag((f[t] - c) ^ (f[f.fcIndex(t)] - c));
        scalar at = uniform01(hashKey(seed, monolayerTriangle, n, 0, 0))*sum(triA);
        label t = 0;
        while (t < f.size() - 1 && at > triA[t]) { at -= triA[t]; ++t; }
        const scalar r1 = std::sqrt(uniform01(hashKey(seed, monolayerR1, n, 0, 0)));
        const scalar r2 = uniform01(hashKey(seed, monolayerR2, n, 0, 0));
        const label facei = local[myProc][faces[j].k];
        const label celli = pp.faceCells()[facei];
        const vector& nf = pp.faceNormals()[facei];
        // one radius off the wall, but never beyond half the wall cell's
        // centre distance: the parcel must stay in its wall cell
        const scalar cellDist = (pp.faceCentres()[facei] - mesh.C()[celli]) & nf;
        const scalar offset = min(radius, 0.5*cellDist);
        point pos =
            (1 - r1)*c + r1*(1 - r2)*f[t] + r1*r2*f[f.fcIndex(t)]
          - offset*nf;
        meshTools::constrainToMeshCentre(mesh, pos);

        parcelType* pPtr = new parcelType(mesh, pos, celli);
        cloud.setParcelThermoProperties(*pPtr, 0);
        pPtr->d() = monolayerDiameter_;
        pPtr->nParticle() = monolayerNParticle_;
        pPtr->U() = Zero;
        pPtr->typeId() = 0;
        pPtr->active(false);
        pPtr->origProc() = -1;
        pPtr->origId() = n;
        cloud.addParticle(pPtr);
        ++nMine;
    }
    reduce(nMine, sumOp<label>());
    Info<< "    " << this->modelName() << ": monolayer of " << nMine
        << " parcels (d = " << monolayerDiameter_ << " m) on patch "
        << pp.name() << ", region area " << total << " m2" << endl;
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::loadDeposit()
{
    CloudType& cloud = this->owner();
    const fvMesh& mesh = cloud.mesh();
    const polyBoundaryMesh& bm = mesh.boundaryMesh();
    
    // The state the output properties expect
    bool haveState = monolayerCreated_;
    label expected = 0;
    forAll(patchIDs_, slot)
    {
        label n = -1;
        this->getModelProperty("remaining_" + bm[patchIDs_[slot]].name(), n);
        if (n >= 0)
        {
            haveState = true;
            expected += n;
        }
        haveState = haveState
         || released_[slot][0] + released_[slot][1] + released_[slot][2] > 0;
    }

    // The hazard of the parcels read (at the start time), aligned with them
    IOobject io
    (
        hazardFieldName, startTimeName_, cloud,
        IOobject::READ_IF_PRESENT, IOobject::NO_WRITE, false
    );
    const bool haveHazard = io.typeHeaderOk<IOField<scalar>>(true);
    scalarField hazard;
    if (haveHazard)
    {
        hazard = IOField<scalar>(io);
        if (hazard.size() != cloud.size())
        {
            FatalErrorInFunction
                << this->modelName() << ": " << io.objectPath() << " holds "
                << hazard.size() << " values for the " << cloud.size()
                << " parcels read from " << io.path() << ": the lagrangian"
                << " files of time " << startTimeName_ << " are truncated or"
                << " come from different writes" << exit(FatalError);
        }
    }

    // The OU state of the lognormal noise, likewise
    scalarField noise;
    const bool lognormal = coeffs_.aeroNoise == aeroNoiseType::lognormal;
    IOobject nio
    (
        noiseFieldName, startTimeName_, cloud,
        IOobject::READ_IF_PRESENT, IOobject::NO_WRITE, false
    );
    const bool haveNoise = lognormal && nio.typeHeaderOk<IOField<scalar>>(true);
    if (haveNoise)
    {
        noise = IOField<scalar>(nio);
        if (noise.size() != cloud.size())
        {
            FatalErrorInFunction
                << this->modelName() << ": " << nio.objectPath() << " holds "
                << noise.size() << " values for the " << cloud.size()
                << " parcels read: the lagrangian files of time "
                << startTimeName_ << " are truncated or come from different"
                << " writes" << exit(FatalError);
        }
    }

    label i = 0;
    label found = 0;
    for (parcelType& p : cloud)
    {
        if (!p.active())
        {
            const label f = depositFace(p);
            if (f >= 0)
            {
                append
                (
                    p, f, haveHazard ? hazard[i] : 0,
                    haveNoise ? noise[i] : std::numeric_limits<scalar>::quiet_NaN()
                );
                ++found;
            }
        }
        ++i;
    }
    if (haveState && lognormal && returnReduce(found > 0 && !haveNoise, orOp<bool>()))
    {
        FatalErrorInFunction
            << this->modelName() << ": restart at time " << startTimeName_
            << ": " << nio.objectPath() << " is missing (the state of each"
            << " deposited parcel's lognormal noise). Restart from an intact"
            << " write time" << exit(FatalError);
    }
    const bool missingHazard = found > 0 && !haveHazard;
    label nFound = found;
    reduce(nFound, sumOp<label>());
    const bool anyMissingHazard = returnReduce(missingHazard, orOp<bool>());

    const fileName lagrangianDir(io.path());
    if (haveState && nFound != expected)
    {
        FatalErrorInFunction
            << this->modelName() << ": restart at time " << startTimeName_
            << " reads " << nFound << " deposited parcels from "
            << lagrangianDir << " but " << outputPropertiesPath()
            << " expects " << expected << ": the lagrangian files are"
            << " missing or truncated. Restart from an intact write time"
            << exit(FatalError);
    }
    if (haveState && anyMissingHazard)
    {
        FatalErrorInFunction
            << this->modelName() << ": restart at time " << startTimeName_
            << ": " << io.objectPath() << " is missing (the hazard spent by"
            << " each deposited parcel). Restart from an intact write time"
            << exit(FatalError);
    }
    if (!haveState && nFound > 0 && monolayer_)
    {
        FatalErrorInFunction
            << this->modelName() << ": time " << startTimeName_ << " holds "
            << nFound << " deposited parcels in " << lagrangianDir
            << " but no wallResuspension state in " << outputPropertiesPath()
            << " (missing or damaged): refusing to lay the monolayer again"
            << " over them. Restart from an intact write time"
            << exit(FatalError);
    }
    if (nFound)
    {
        Info<< "    " << this->modelName() << ": " << nFound
            << " deposited parcels read at time " << startTimeName_
            << (haveHazard ? " with their hazard" : "") << endl;
    }
}


// * * * * * * * * * * * * * * * * Deposit * * * * * * * * * * * * * * * * //

template<class CloudType>
Foam::label Foam::WallResuspension<CloudType>::depositFace
(
    const parcelType& p
) const
{
    const labelList& faces = cellDepositFaces_[p.cell()];
    if (faces.empty()) return -1;
    if (faces.size() == 1) return faces[0];
    const point x(p.position());
    label best = faces[0];
    for (const label f : faces)
    {
        if (magSqr(faceCentre_[f] - x) < magSqr(faceCentre_[best] - x)) best = f;
    }
    return best;
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::append
(
    parcelType& p,
    const label f,
    const scalar hazard,
    const scalar noiseY
)
{
    // The parcel's constants, functions of its identity only
    const uint64_t seed = coeffs_.seed;
    const label proc = p.origProc(), id = p.origId();
    const scalar adhesion = adhesionForce
    (
        coeffs_.meanAdhesion(), coeffs_.adhesionSpread,
        standardNormal(seed, adhesionStream, proc, id, 0)
    );
    const scalar X =
        coeffs_.aeroNoise == aeroNoiseType::quenched
      ? max(scalar(0), 1 + coeffs_.aeroCv*standardNormal(seed, aeroStream, proc, id, 0))
      : scalar(1);
    const scalar radius = 0.5*p.d();
    const particleState ps{radius, p.rho(), coeffs_.contactRadius, adhesion};
    const scalar Fg = weight(radius, p.rho(), mag(this->owner().g().value()));
    for (label m = 0; m < nMech_; ++m)
    {
        const rateTerms t = mechanismTerms
        (
            mech_[m], ps, Fg, coeffs_.lift, coeffs_.frictionCoefficient, X
        );
        resisting_.append(t.resisting);
        dragArm_.append(t.dragArm);
        liftArm_.append(t.liftArm);
    }
    parcel_.append(&p);
    face_.append(f);
    origProc_.append(proc);
    origId_.append(id);
    if (coeffs_.aeroNoise == aeroNoiseType::lognormal)
    {
        // Y(0) ~ N(0, 1), stationary start, from the identity
        noiseY_.append
        (
            std::isnan(noiseY)
          ? standardNormal(seed, noiseStartStream, proc, id, 0) : noiseY
        );
        noiseX_.append(lognormalAeroFactor(coeffs_.aeroCv, noiseY_.last()));
    }
    budget_.append(-std::log(uniform01(hashKey(seed, budgetStream, proc, id, 0))));
    hazard_.append(hazard);
    mass_.append(p.mass()*p.nParticle());
    faceCount_[f]++;
    faceMass_[f] += mass_.last();
}


template<class CloudType>
Foam::label Foam::WallResuspension<CloudType>::collectNewDeposit()
{
    CloudType& cloud = this->owner();
    DynamicList<parcelType*> fresh;
    label nOrphan = 0;
    for (parcelType& p : cloud)
    {
        if (p.active()) continue;
        const label f = depositFace(p);
        if (f < 0)
        {
            ++nOrphan;      // inactive but not in a deposit-wall cell
            continue;
        }
        append(p, f, 0);
        fresh.append(&p);
    }
    for (parcelType* p : fresh) cloud.remove(p);
    return nOrphan;
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::holdDeposit()
{
    if (held_) return;
    CloudType& cloud = this->owner();
    for (parcelType* p : parcel_) cloud.remove(p);
    held_ = true;
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::returnDeposit()
{
    if (!held_) return;
    CloudType& cloud = this->owner();
    for (parcelType* p : parcel_) cloud.addParticle(p);
    held_ = false;
}


template<class CloudType>
Foam::labelList Foam::WallResuspension<CloudType>::countDeposit() const
{
    labelList n(patchIDs_.size(), Zero);
    forAll(patchIDs_, slot)
    {
        for (label f = faceStart_[slot]; f < faceStart_[slot + 1]; ++f)
        {
            n[slot] += faceCount_[f];
        }
    }
    Pstream::listCombineGather(n, plusEqOp<label>());
    Pstream::listCombineScatter(n);
    return n;
}


// * * * * * * * * * * * * * * * * * Steps * * * * * * * * * * * * * * * * //

template<class CloudType>
void Foam::WallResuspension<CloudType>::updateFaceState()
{
    const CloudType& cloud = this->owner();
    const fvMesh& mesh = cloud.mesh();
    const volVectorField& U = cloud.U();
    const volScalarField& rhoC = cloud.rho();
    const volScalarField& muC = cloud.mu();

    const turbulenceModel* turb =
        mesh.findObject<turbulenceModel>(turbulenceModel::propertiesName);
    if (!turb)
    {
        // e.g. DPMFoam registers "turbulenceProperties.air"
        const auto all = mesh.lookupClass<turbulenceModel>();
        if (all.size()) turb = *all.cbegin();
    }

    forAll(patchIDs_, slot)
    {
        const label patchi = patchIDs_[slot];
        const fvPatch& fvp = mesh.boundary()[patchi];
        const scalarField nuEff
        (
            turb
          ? turb->nuEff(patchi)()
          : scalarField
            (
                muC.boundaryField()[patchi].patchInternalField()
               /rhoC.boundaryField()[patchi].patchInternalField()
            )
        );
        const vectorField n(fvp.nf());
        vectorField dU
        (
            U.boundaryField()[patchi].patchInternalField()
          - U.boundaryField()[patchi]
        );
        dU -= (dU & n)*n;
        const scalarField& deltaCoeffs = fvp.deltaCoeffs();
        forAll(fvp, i)
        {
            const label f = faceStart_[slot] + i;
            const label celli = faceCell_[f];
            const fluidState fluid{rhoC[celli], muC[celli]/rhoC[celli]};
            const scalar u = std::sqrt(nuEff[i]*deltaCoeffs[i]*mag(dU[i]));
            uTau_[f] = u;
            dragScale_[f] = dragPerRadiusSquared(fluid, u);
            liftScale_[f] = resuspension::liftScale(coeffs_.lift, fluid, u);
            hazardRate_[f] = coeffs_.k(fluid, u);
        }
    }
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::advanceNoise(const scalar dt)
{
    // Exact OU step over dt (docs/noise.md), Z keyed by identity and time
    // index: the same for every decomposition and after a restart
    scalar a, b;
    ouStepCoefficients(dt, coeffs_.aeroCorrelationTime, a, b);
    const uint64_t seed = coeffs_.seed;
    const label timeIndex = this->owner().mesh().time().timeIndex();
    const scalar cv = coeffs_.aeroCv;
    forAll(noiseY_, i)
    {
        scalar Y = a*noiseY_[i];
        if (b > 0)
        {
            Y += b*standardNormal(seed, noiseStream, origProc_[i], origId_[i], timeIndex);
        }
        noiseY_[i] = Y;
        noiseX_[i] = lognormalAeroFactor(cv, Y);
    }
}


template<class CloudType>
template<class DrivingForce>
void Foam::WallResuspension<CloudType>::integrateHazard
(
    const DrivingForce& driving,
    const scalar dt,
    DynamicList<label>& gone,
    label& nBiased,
    scalar& maxHazardStep
)
{
    const label n = parcel_.size();
    for (label i = 0; i < n; ++i)
    {
        const label f = face_[i];
        const scalar D = driving(i, f);
        const scalar rdt = D > 0 ? dt*hazardRate_[f]*shape_(resisting_[i]/D) : 0;
        const scalar H = hazard_[i] + rdt;
        hazard_[i] = H;
        maxHazardStep = max(maxHazardStep, rdt);
        nBiased += rdt > maxHazardStep_;
        if (H >= budget_[i]) gone.append(i);
    }
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::release
(
    DynamicList<parcelType*>& releasedParcels,
    DynamicList<label>& releasedFace,
    DynamicList<label>& releasedMechanism,
    label& nBiased,
    scalar& maxHazardStep
)
{
    const scalar dt = this->owner().mesh().time().deltaTValue();
    const label timeIndex = this->owner().mesh().time().timeIndex();
    const label n = parcel_.size();
    DynamicList<label> gone;

    // The lognormal noise is updated, then used ("update, then use")
    const bool lognormal = coeffs_.aeroNoise == aeroNoiseType::lognormal;
    if (lognormal) advanceNoise(dt);

    // The hot loop: hazard of every deposited parcel (reads the arrays only)
    if (nMech_ == 1 && lognormal)
    {
        integrateHazard
        (
            [this](label i, label f)
            {
                return noiseX_[i]
                   *(dragArm_[i]*dragScale_[f] + liftArm_[i]*liftScale_[f]);
            },
            dt, gone, nBiased, maxHazardStep
        );
    }
    else if (nMech_ == 1 && coeffs_.lift == liftType::none)
    {
        integrateHazard
        (
            [this](label i, label f) { return dragArm_[i]*dragScale_[f]; },
            dt, gone, nBiased, maxHazardStep
        );
    }
    else if (nMech_ == 1)
    {
        integrateHazard
        (
            [this](label i, label f)
            {
                return dragArm_[i]*dragScale_[f] + liftArm_[i]*liftScale_[f];
            },
            dt, gone, nBiased, maxHazardStep
        );
    }
    else
    {
        for (label i = 0; i < n; ++i)
        {
            scalar rdt = 0;
            for (label m = 0; m < nMech_; ++m) rdt += dt*rate(i, m);
            hazard_[i] += rdt;
            if (rdt > maxHazardStep) maxHazardStep = rdt;
            nBiased += rdt > maxHazardStep_;
            if (hazard_[i] >= budget_[i]) gone.append(i);
        }
    }
    if (gone.empty()) return;

    // The released: which mechanism fired, then out of the arrays
    const uint64_t seed = coeffs_.seed;
    for (const label i : gone)
    {
        parcelType& p = *parcel_[i];
        label m = 0;
        if (nMech_ > 1)
        {
            scalar r[3] = {0, 0, 0}, total = 0;
            for (label k = 0; k < nMech_; ++k) total += (r[k] = rate(i, k));
            scalar u = uniform01
            (
                hashKey(seed, mechanismStream, p.origProc(), p.origId(), timeIndex)
            )*total;
            while (m < nMech_ - 1 && (u >= r[m] || r[m] <= 0)) { u -= r[m]; ++m; }
        }
        releasedParcels.append(&p);
        releasedFace.append(face_[i]);
        releasedMechanism.append(label(mech_[m]));
        faceCount_[face_[i]]--;
        faceMass_[face_[i]] =
            faceCount_[face_[i]] ? faceMass_[face_[i]] - mass_[i] : 0;
    }

    // Compact, keeping the order of the rest
    label j = gone[0];
    label g = 0;
    for (label i = gone[0]; i < n; ++i)
    {
        if (g < gone.size() && gone[g] == i) { ++g; continue; }
        parcel_[j] = parcel_[i];
        face_[j] = face_[i];
        origProc_[j] = origProc_[i];
        origId_[j] = origId_[i];
        if (lognormal)
        {
            noiseY_[j] = noiseY_[i];
            noiseX_[j] = noiseX_[i];
        }
        budget_[j] = budget_[i];
        hazard_[j] = hazard_[i];
        mass_[j] = mass_[i];
        for (label m = 0; m < nMech_; ++m)
        {
            resisting_[j*nMech_ + m] = resisting_[i*nMech_ + m];
            dragArm_[j*nMech_ + m] = dragArm_[i*nMech_ + m];
            liftArm_[j*nMech_ + m] = liftArm_[i*nMech_ + m];
        }
        ++j;
    }
    for (DynamicList<scalar>* a : {&budget_, &hazard_, &mass_}) a->setSize(j);
    for (DynamicList<scalar>* a : {&resisting_, &dragArm_, &liftArm_})
    {
        a->setSize(j*nMech_);
    }
    parcel_.setSize(j);
    face_.setSize(j);
    origProc_.setSize(j);
    origId_.setSize(j);
    if (lognormal)
    {
        noiseY_.setSize(j);
        noiseX_.setSize(j);
    }
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::reentrain(parcelType& p, const label f)
{
    CloudType& cloud = this->owner();
    const vector& n = faceNormal_[f];
    const scalar dist = (faceCentre_[f] - p.position()) & n;
    p.active(true);
    p.typeId() = releasedTypeId;
    p.U() = cloud.U()[p.cell()];
    if (dist < 0.5*p.d())
    {
        p.track(-(0.5*p.d() - dist)*n, 0);
    }
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::reduceCounters
(
    const labelList& releasedFace,
    const labelList& releasedMechanism,
    const scalarList& releasedMass
)
{
    // One reduction for everything summed: per slot remaining, remaining
    // mass, sum of u* over the remaining parcels, area-weighted u* and area
    // of the region, released per mechanism and released mass
    const label nSlots = patchIDs_.size();
    enum { nRem, mRem, uRem, uA, A, rel0, rel1, rel2, mRel, width };
    scalarList sums(width*nSlots, Zero);
    forAll(patchIDs_, slot)
    {
        scalar* s = &sums[width*slot];
        for (label f = faceStart_[slot]; f < faceStart_[slot + 1]; ++f)
        {
            s[nRem] += faceCount_[f];
            s[mRem] += faceMass_[f];
            s[uRem] += faceCount_[f]*uTau_[f];
            if (inRegion_[f])
            {
                s[uA] += faceArea_[f]*uTau_[f];
                s[A] += faceArea_[f];
            }
        }
    }
    forAll(releasedFace, k)
    {
        scalar* s = &sums[width*slotOf(releasedFace[k])];
        s[rel0 + releasedMechanism[k]] += 1;
        s[mRel] += releasedMass[k];
    }
    Pstream::listCombineGather(sums, plusEqOp<scalar>());
    Pstream::listCombineScatter(sums);

    forAll(patchIDs_, slot)
    {
        const scalar* s = &sums[width*slot];
        remaining_[slot] = label(s[nRem] + 0.5);
        remainingMass_[slot] = s[mRem];
        sumUTauDeposit_[slot] = s[uRem];
        uTauMean_[slot] = s[A] > 0 ? s[uA]/s[A] : 0;
        for (label m = 0; m < 3; ++m)
        {
            released_[slot][m] += label(s[rel0 + m] + 0.5);
        }
        releasedMass_[slot] += s[mRel];
    }
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::writeSeries()
{
    const fvMesh& mesh = this->owner().mesh();
    const polyBoundaryMesh& bm = mesh.boundaryMesh();
    const Time& time = mesh.time();
    const label nSlots = patchIDs_.size();

    if (Pstream::master() && files_.empty())
    {
        const fileName dir(this->outputDir()/time.timeName(time.startTime().value()));
        mkDir(dir);
        files_.setSize(nSlots);
        forAll(patchIDs_, slot)
        {
            const word& pn = bm[patchIDs_[slot]].name();
            files_.set(slot, new OFstream(dir/pn + ".dat"));
            OFstream& os = files_[slot];
            os.precision(12);
            os  << "# wallResuspension " << this->modelName() << " patch "
                << pn << " (SI units: s, m/s, kg)" << nl
                << "# time u_tau deposited released remaining"
                << " fraction_remaining released_rolling released_sliding"
                << " released_pulloff deposited_mass u_tau_deposit" << endl;
        }
    }

    forAll(patchIDs_, slot)
    {
        const word& pn = bm[patchIDs_[slot]].name();
        const label nReleased =
            released_[slot][0] + released_[slot][1] + released_[slot][2];
        const label deposited = remaining_[slot] + nReleased;
        const scalar fraction =
            deposited > 0 ? scalar(remaining_[slot])/deposited : 1;
        const scalar uDeposit =
            remaining_[slot] > 0 ? sumUTauDeposit_[slot]/remaining_[slot] : 0;

        Info<< "    " << this->modelName() << " " << pn << ": u* = "
            << uTauMean_[slot] << " m/s, remaining " << remaining_[slot]
            << "/" << deposited << " (" << fraction << "), released "
            << nReleased << " (rolling " << released_[slot][0]
            << ", sliding " << released_[slot][1]
            << ", pulloff " << released_[slot][2] << ")";
        if (slot == nSlots - 1)
        {
            Info<< ", model time " << modelTime_ << " s";
        }
        Info<< endl;

        if (Pstream::master())
        {
            files_[slot]
                << time.value() << ' ' << uTauMean_[slot] << ' ' << deposited
                << ' ' << nReleased << ' ' << remaining_[slot] << ' '
                << fraction << ' ' << released_[slot][0] << ' '
                << released_[slot][1] << ' ' << released_[slot][2] << ' '
                << remainingMass_[slot] << ' ' << uDeposit << endl;
        }
    }
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::writeFaceHistory()
{
    if (faceHistoryInterval_ <= 0) return;
    const fvMesh& mesh = this->owner().mesh();
    const polyBoundaryMesh& bm = mesh.boundaryMesh();
    const Time& time = mesh.time();
    const scalar t = time.value();
    if (t < lastHistoryTime_ + faceHistoryInterval_*(1 - 1e-9)) return;
    // (every processor takes part in the gathers: 'first' must not depend on
    // the master-only files)
    const bool first = lastHistoryTime_ < -0.5*GREAT;
    lastHistoryTime_ = t;

    const label myProc = Pstream::myProcNo();
    if (first && Pstream::master())
    {
        historyFiles_.setSize(patchIDs_.size());
    }
    forAll(patchIDs_, slot)
    {
        const label f0 = faceStart_[slot], nf = faceStart_[slot + 1] - f0;
        // Every processor's faces, in a decomposition-independent order on
        // the master: by face centre (x, then y, then z)
        List<scalarField> u(Pstream::nProcs());
        u[myProc] = SubField<scalar>(uTau_, nf, f0);
        Pstream::gatherList(u);
        List<vectorField> c(Pstream::nProcs());
        List<scalarField> a(Pstream::nProcs());
        List<labelList> count(Pstream::nProcs());
        if (first)
        {
            c[myProc] = SubField<vector>(faceCentre_, nf, f0);
            a[myProc] = SubField<scalar>(faceArea_, nf, f0);
            count[myProc] = SubList<label>(faceCount_, nf, f0);
            Pstream::gatherList(c);
            Pstream::gatherList(a);
            Pstream::gatherList(count);
        }
        if (!Pstream::master()) continue;

        const scalarField allU(ListListOps::combine<scalarField>(u, accessOp<scalarField>()));
        if (first)
        {
            const vectorField allC(ListListOps::combine<vectorField>(c, accessOp<vectorField>()));
            const scalarField allA(ListListOps::combine<scalarField>(a, accessOp<scalarField>()));
            const labelList allN(ListListOps::combine<labelList>(count, accessOp<labelList>()));
            historyOrder_.setSize(patchIDs_.size());
            labelList& order = historyOrder_[slot];
            order.setSize(allC.size());
            std::iota(order.begin(), order.end(), 0);
            std::sort
            (
                order.begin(), order.end(),
                [&](label i, label j)
                {
                    const point& pa = allC[i];
                    const point& pb = allC[j];
                    if (pa.x() != pb.x()) return pa.x() < pb.x();
                    if (pa.y() != pb.y()) return pa.y() < pb.y();
                    return pa.z() < pb.z();
                }
            );
            const fileName dir(this->outputDir()/time.timeName(time.startTime().value()));
            mkDir(dir);
            const word& pn = bm[patchIDs_[slot]].name();
            OFstream facesFile(dir/pn + "_faces.dat");
            facesFile.precision(12);
            facesFile
                << "# wallResuspension " << this->modelName() << " patch " << pn
                << ": deposit faces in the column order of " << pn
                << "_uTau.dat (SI units: m, m2)" << nl
                << "# x y z area deposited" << nl;
            for (const label k : order)
            {
                facesFile
                    << allC[k].x() << ' ' << allC[k].y() << ' ' << allC[k].z()
                    << ' ' << allA[k] << ' ' << allN[k] << nl;
            }
            historyFiles_.set(slot, new OFstream(dir/pn + "_uTau.dat"));
            historyFiles_[slot].precision(8);
            historyFiles_[slot]
                << "# wallResuspension " << this->modelName() << " patch "
                << pn << ": time [s], then u* [m/s] of each face of " << pn
                << "_faces.dat, every " << faceHistoryInterval_ << " s" << nl;
        }
        OFstream& os = historyFiles_[slot];
        os << t;
        for (const label k : historyOrder_[slot]) os << ' ' << allU[k];
        os << endl;
    }
}


// * * * * * * * * * * * * * * * * * Write * * * * * * * * * * * * * * * * //

template<class CloudType>
void Foam::WallResuspension<CloudType>::writeParcelField
(
    const word& name,
    const UList<scalar>& values
) const
{
    // The deposit is back in the cloud, after the airborne parcels and in
    // the order of the arrays (returnDeposit): walk both together
    const CloudType& cloud = this->owner();
    IOField<scalar> field
    (
        cloud.fieldIOobject(name, IOobject::NO_READ),
        cloud.size()
    );
    label i = 0, j = 0;
    for (const parcelType& p : cloud)
    {
        const bool mine = j < parcel_.size() && &p == parcel_[j];
        field[i++] = mine ? values[j++] : 0;
    }
    if (j != parcel_.size())
    {
        FatalErrorInFunction
            << this->modelName() << ": " << parcel_.size() - j << " deposited"
            << " parcels are not in the cloud at write time" << exit(FatalError);
    }
    // binary: the state must restart exactly
    field.writeObject
    (
        IOstream::BINARY, IOstream::currentVersion,
        cloud.mesh().time().writeCompression(), cloud.size() > 0
    );
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::writeHazard() const
{
    writeParcelField(hazardFieldName, hazard_);
    if (coeffs_.aeroNoise == aeroNoiseType::lognormal)
    {
        writeParcelField(noiseFieldName, noiseY_);
    }
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::writeProperties()
{
    const polyBoundaryMesh& bm = this->owner().mesh().boundaryMesh();
    const labelList remaining(countDeposit());
    forAll(patchIDs_, slot)
    {
        const word& pn = bm[patchIDs_[slot]].name();
        labelList r(3);
        forAll(r, m) r[m] = released_[slot][m];
        this->setModelProperty("released_" + pn, r);
        this->setModelProperty("releasedMass_" + pn, releasedMass_[slot]);
        this->setModelProperty("remaining_" + pn, remaining[slot]);
    }
    this->setModelProperty("monolayerCreated", monolayerCreated_);
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::writeFields() const
{
    const fvMesh& mesh = this->owner().mesh();
    const label nFaces = faceArea_.size();
    scalarField number(nFaces, Zero), mass(nFaces, Zero), rate(nFaces, Zero);
    forAll(parcel_, i)
    {
        const label f = face_[i];
        const scalar nP = parcel_[i]->nParticle();
        scalar r = 0;
        for (label m = 0; m < nMech_; ++m) r += this->rate(i, m);
        number[f] += nP;
        mass[f] += mass_[i];
        rate[f] += nP*r;
    }
    number /= faceArea_;
    mass /= faceArea_;
    rate /= faceArea_;

    const auto writeOne = [&]
    (
        const word& name, const dimensionSet& dims, const scalarField& values
    )
    {
        volScalarField fld
        (
            IOobject
            (
                "resuspension" + name, mesh.time().timeName(), mesh,
                IOobject::NO_READ, IOobject::NO_WRITE, false
            ),
            mesh,
            dimensionedScalar(dims, Zero),
            calculatedFvPatchScalarField::typeName
        );
        forAll(patchIDs_, slot)
        {
            const label f0 = faceStart_[slot];
            fld.boundaryFieldRef()[patchIDs_[slot]] ==
                scalarField(SubField<scalar>(values, faceStart_[slot + 1] - f0, f0));
        }
        fld.write();
    };
    writeOne("DepositedNumber", dimless/dimArea, number);
    writeOne("DepositedMass", dimMass/dimArea, mass);
    writeOne("ReleaseRate", dimless/dimArea/dimTime, rate);
    writeOne("FrictionVelocity", dimVelocity, uTau_);
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::write()
{
    // Hosts that write the time before evolving the cloud had it written in
    // preEvolve, as of the parcels then written
    if (!writtenBeforeEvolve_)
    {
        writeHazard();
        writeProperties();
    }
    writeFields();
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

template<class CloudType>
Foam::WallResuspension<CloudType>::WallResuspension
(
    const dictionary& dict,
    CloudType& owner,
    const word& modelName
)
:
    CloudFunctionObject<CloudType>(dict, owner, modelName, typeName),
    coeffs_(),
    patchIDs_(),
    releaseMode_(releaseModeType::remove),
    maxReleaseProbability_(0.2),
    maxHazardStep_(0),
    faceHistoryInterval_(0),
    nMech_(1),
    mech_(mechanismType::rolling),
    shape_(false, 0),
    monolayer_(false),
    monolayerPatch_(-1),
    monolayerN_(0),
    monolayerDiameter_(0),
    monolayerNParticle_(1),
    monolayerHasBox_(false),
    monolayerBox_(),
    monolayerCreated_(false),
    held_(false),
    loaded_(false),
    startTimeName_(owner.mesh().time().timeName()),
    writtenBeforeEvolve_(false),
    modelTime_(0),
    lastHistoryTime_(-GREAT)
{
    const checkedDictionary cd(this->coeffDict(), {"type", "defaultCoeffs"});
    readControls(cd);
    readMonolayer(cd);
    coeffs_ = resuspensionCoeffs(cd);
    cd.checkUnknown();

    if (coeffs_.mechanism == mechanismType::all)
    {
        nMech_ = 3;
        mech_ = {mechanismType::rolling, mechanismType::sliding, mechanismType::pulloff};
    }
    else
    {
        nMech_ = 1;
        mech_[0] = coeffs_.mechanism;
    }
    shape_ = rateShape
    (
        coeffs_.aeroNoise == aeroNoiseType::annealed, coeffs_.aeroCv
    );

    buildGeometry();

    const label nSlots = patchIDs_.size();
    released_.setSize(nSlots, FixedList<label, 3>(Zero));
    releasedMass_.setSize(nSlots, Zero);
    remaining_.setSize(nSlots, Zero);
    remainingMass_.setSize(nSlots, Zero);
    sumUTauDeposit_.setSize(nSlots, Zero);
    uTauMean_.setSize(nSlots, Zero);
    const polyBoundaryMesh& bm = owner.mesh().boundaryMesh();
    forAll(patchIDs_, slot)
    {
        const word& pn = bm[patchIDs_[slot]].name();
        labelList r(3, Zero);
        this->getModelProperty("released_" + pn, r);
        if (r.size() == 3) forAll(r, m) released_[slot][m] = r[m];
        this->getModelProperty("releasedMass_" + pn, releasedMass_[slot]);
    }
    this->getModelProperty("monolayerCreated", monolayerCreated_);

    Info<< "    " << typeName << " " << modelName << ": patches "
        << cd.dict().get<wordList>("patches") << ", releaseMode "
        << releaseModeTypeNames[releaseMode_] << nl;
    coeffs_.write(Info);
    if (monolayerCreated_)
    {
        Info<< "    restart: monolayer already created; released so far "
            << released_ << endl;
    }
}


template<class CloudType>
Foam::WallResuspension<CloudType>::WallResuspension
(
    const WallResuspension<CloudType>& wr
)
:
    CloudFunctionObject<CloudType>(wr),
    coeffs_(wr.coeffs_),
    patchIDs_(wr.patchIDs_),
    releaseMode_(wr.releaseMode_),
    maxReleaseProbability_(wr.maxReleaseProbability_),
    maxHazardStep_(wr.maxHazardStep_),
    faceHistoryInterval_(wr.faceHistoryInterval_),
    nMech_(wr.nMech_),
    mech_(wr.mech_),
    shape_(wr.shape_),
    monolayer_(wr.monolayer_),
    monolayerPatch_(wr.monolayerPatch_),
    monolayerN_(wr.monolayerN_),
    monolayerDiameter_(wr.monolayerDiameter_),
    monolayerNParticle_(wr.monolayerNParticle_),
    monolayerHasBox_(wr.monolayerHasBox_),
    monolayerBox_(wr.monolayerBox_),
    monolayerCreated_(wr.monolayerCreated_),
    cellDepositFaces_(wr.cellDepositFaces_),
    faceStart_(wr.faceStart_),
    inRegion_(wr.inRegion_),
    faceArea_(wr.faceArea_),
    faceCentre_(wr.faceCentre_),
    faceNormal_(wr.faceNormal_),
    faceCell_(wr.faceCell_),
    meshFace_(wr.meshFace_),
    faceCount_(wr.faceArea_.size(), Zero),
    faceMass_(wr.faceArea_.size(), Zero),
    uTau_(wr.uTau_),
    dragScale_(wr.dragScale_),
    liftScale_(wr.liftScale_),
    hazardRate_(wr.hazardRate_),
    held_(false),
    loaded_(false),
    startTimeName_(wr.startTimeName_),
    released_(wr.released_),
    releasedMass_(wr.releasedMass_),
    remaining_(wr.remaining_),
    remainingMass_(wr.remainingMass_),
    sumUTauDeposit_(wr.sumUTauDeposit_),
    uTauMean_(wr.uTauMean_),
    writtenBeforeEvolve_(false),
    modelTime_(0),
    lastHistoryTime_(-GREAT)
{}


// * * * * * * * * * * * * * * * * Destructor  * * * * * * * * * * * * * * * //

template<class CloudType>
Foam::WallResuspension<CloudType>::~WallResuspension()
{
    // A deposit held out of the cloud at the end of the run is ours to free
    if (held_)
    {
        for (parcelType* p : parcel_) delete p;
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

template<class CloudType>
void Foam::WallResuspension<CloudType>::preEvolve()
{
    const auto clock0 = std::chrono::steady_clock::now();
    const Time& time = this->owner().mesh().time();

    if (!loaded_)
    {
        checkSetUp();
        loadDeposit();
        loaded_ = true;
    }

    // Hosts that evolve the cloud after writing the time (the stock
    // icoUncoupledKinematicCloud function object) have already written this
    // write time's parcels: write the hazard and counters as of now, aligned
    // with what was written, so that a restart starts from a consistent state
    // (the deposit was held out of the cloud when it was written: it is
    // returned and the cloud's files of this time are written again with it)
    writtenBeforeEvolve_ =
        time.writeTime() && isFile(time.timePath()/"uniform"/"time");
    if (writtenBeforeEvolve_)
    {
        returnDeposit();
        this->owner().write();
        writeHazard();
        writeProperties();
    }

    // Hold the deposit out of the cloud while it moves: deposited parcels do
    // not move, and the stock tracking would otherwise interpolate the flow
    // and evaluate the particle forces for each of them several times a step
    // (and the deposit would collide). It stays out between steps, except at
    // write times and for two-way coupled clouds (whose coupling fields are
    // computed from the parcels after the step), so that a step touches no
    // parcel's memory: the per-step work reads the arrays only.
    holdDeposit();
    if (monolayer_ && !monolayerCreated_)
    {
        createMonolayer();
        monolayerCreated_ = true;
        collectNewDeposit();
    }
    modelTime_ = seconds(clock0);
    CloudFunctionObject<CloudType>::preEvolve();
}


template<class CloudType>
void Foam::WallResuspension<CloudType>::postEvolve()
{
    const auto clock0 = std::chrono::steady_clock::now();

    // What this step's motion deposited joins the held deposit
    label nOrphan = collectNewDeposit();

    updateFaceState();

    DynamicList<parcelType*> releasedParcels;
    DynamicList<label> releasedFace, releasedMechanism;
    label nBiased = 0;
    scalar maxHazardStep = 0;
    release(releasedParcels, releasedFace, releasedMechanism, nBiased, maxHazardStep);

    // Released parcels: removed, or back into the flow; the rest of the
    // deposit returns to the cloud after the airborne parcels
    scalarList releasedMass(releasedParcels.size());
    forAll(releasedParcels, k)
    {
        parcelType* p = releasedParcels[k];
        releasedMass[k] = p->mass()*p->nParticle();
        if (releaseMode_ == releaseModeType::remove)
        {
            delete p;
        }
        else
        {
            this->owner().addParticle(p);
            reentrain(*p, releasedFace[k]);
        }
    }
    if (this->owner().solution().coupled() || this->owner().mesh().time().writeTime())
    {
        returnDeposit();
    }

    reduceCounters(releasedFace, releasedMechanism, releasedMass);
    {
        // the warnings' counts, in one more reduction
        scalarList w({scalar(nOrphan), scalar(nBiased)});
        Pstream::listCombineGather(w, plusEqOp<scalar>());
        Pstream::listCombineScatter(w);
        nOrphan = label(w[0]);
        nBiased = label(w[1]);
        if (nBiased) reduce(maxHazardStep, maxOp<scalar>());
    }
    writeFaceHistory();
    modelTime_ += seconds(clock0);
    writeSeries();

    if (nOrphan)
    {
        WarningInFunction
            << this->modelName() << ": " << nOrphan << " inactive parcels are"
            << " not in a cell next to the deposit patches " << patchIDs_
            << " and are not considered for release" << endl;
    }
    if (nBiased)
    {
        WarningInFunction
            << this->modelName() << ": " << nBiased << " parcels with release"
            << " probability per step above maxReleaseProbability "
            << maxReleaseProbability_ << " (max " << -std::expm1(-maxHazardStep)
            << "): reduce deltaT to resolve the change of the rate within a"
            << " step" << endl;
    }

    CloudFunctionObject<CloudType>::postEvolve();
}
